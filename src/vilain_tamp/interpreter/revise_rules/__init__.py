"""The rules of the rules reviser, one kind of feedback per module.

`rules_reviser.revise_problem` chooses the rule; `draft` holds the revision being built and
the edits the rules share; `reach` turns a motion failure into a `CanNotReach` fact; `state`
corrects initial facts the world contradicts; `fit` answers an object too large for its target.
"""
