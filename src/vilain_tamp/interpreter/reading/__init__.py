"""The semantic reader of instructions (see reader.py for the stages and instructions.py for use).

Nothing is imported here, so the vocabulary (words.py) can be imported alone.
"""
