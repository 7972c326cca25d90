"""PDDL problems: the value (`value`), reading text strictly (`reader`, `reader_state`, `syntax`,
`objects`, `init_goal`, `facts`), writing it (`writer`), and `parse_problem` (`parse`), which reads
and validates in one call and never raises. The names below are the package's public face.
"""

from vilain_tamp.symbolic.problem.parse import ParsedProblem, parse_problem
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem

__all__ = ["ParsedProblem", "Problem", "parse_problem", "write_problem"]
