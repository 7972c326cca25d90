"""ViLaIn's three estimators (objects, initial state, goal) and the conversation they share with the
reviser and the baseline: prompts from text files, strict answers, bounded retries, call records."""

from vilain_tamp.interpreter.vilain.estimators.conversation import (
    CallLedger,
    ModelCall,
    Speaker,
    converse,
    model_name_of,
)
from vilain_tamp.interpreter.vilain.estimators.examples import Example, parse_examples
from vilain_tamp.interpreter.vilain.estimators.goal import GoalEstimate, GoalEstimator
from vilain_tamp.interpreter.vilain.estimators.initial_state import InitialStateEstimator, SectionEstimate
from vilain_tamp.interpreter.vilain.estimators.objects import (
    FIXED_LOCATIONS,
    ObjectEstimate,
    ObjectEstimator,
    SceneObject,
)

__all__ = [
    "CallLedger",
    "Example",
    "FIXED_LOCATIONS",
    "GoalEstimate",
    "GoalEstimator",
    "InitialStateEstimator",
    "ModelCall",
    "ObjectEstimate",
    "ObjectEstimator",
    "SceneObject",
    "SectionEstimate",
    "Speaker",
    "converse",
    "model_name_of",
    "parse_examples",
]
