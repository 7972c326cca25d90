"""TAMP: sequence-before-satisfy over the symbolic and the motion level."""
