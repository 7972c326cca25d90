"""The motion level: a task constructor of stages and containers with stored failures."""
