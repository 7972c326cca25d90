"""Interpreters: from an instruction and an observation to a PDDL problem, and its revision."""
