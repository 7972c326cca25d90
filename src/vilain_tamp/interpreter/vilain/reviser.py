"""The reviser (paper IV-C): re-prompt with the failure feedback, get back a complete revised problem.

The prompt restates the task, the predicates and actions with their descriptions, the first
problem, every earlier round (the feedback and the revision that answered it) and the latest
feedback; the model answers with a whole `(define (problem ...))`, read and validated like every
answer. A revision that does not validate is asked for again with the validator's issues; after
the retries it is returned as text with `error` set, and the pipeline's validation turns it into
task-planner feedback for the next round.

What is sent is bounded: an answer too long to be a problem is kept (and shown in later rounds) as
a one-line comment with its length, never as itself; every problem and feedback shown is cut at
`MAX_SHOWN_CHARS`, and the earlier rounds together at `MAX_ROUNDS_CHARS` (the oldest go first),
each cut saying how much it left out.
"""

from __future__ import annotations

from typing import Callable

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History, Proposal
from vilain_tamp.interpreter.vilain.answers.pddl import last_block, parse_problem_answer
from vilain_tamp.interpreter.vilain.answers.text import MAX_ANSWER_CHARS, AnswerError, strip_fences
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, Speaker, converse, shown_answer
from vilain_tamp.interpreter.vilain.estimators.prompting import (
    actions_as_pddl,
    describe_actions,
    describe_predicates,
    describe_types,
    render,
)
from vilain_tamp.models.base import ChatMessage
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.writer import write_problem

PURPOSE = "reviser"
EXPECTED = "Answer again with only the complete revised problem, (define (problem ...) ...), and nothing else."
EXPECTED_AUTHORS = ("Work through it step by step again, and end with the complete revised problem as one "
                    "(define (problem ...) ...) block.")
MAX_SHOWN_CHARS = 20_000  # one problem or one feedback as shown (this domain's are a few kilobytes)
MAX_ROUNDS_CHARS = 60_000  # all earlier rounds together


def clip(text: str, limit: int = MAX_SHOWN_CHARS, what: str = "text") -> str:
    """`text`, cut at `limit` characters with a line saying how much of the `what` was left out."""
    if len(text) <= limit:
        return text
    return f"{text[:limit]}\n... ({len(text) - limit:,} more characters of the {what} left out)"


def render_rounds(history: History, template: str, show: Callable[[str], str],
                  limit: int = MAX_ROUNDS_CHARS) -> str:
    """Earlier rounds, oldest first: the feedback of each and the revision that answered it.

    Each feedback and revision is clipped; when the rounds together pass `limit`, the oldest are
    left out (named by a line) so the most recent ones, which matter most, are kept whole.
    """
    rounds = [
        render(template, number=str(number), feedback=clip(feedback.render(), what="feedback"),
               revision=clip(show(revision), what="problem"))
        for number, (revision, feedback) in enumerate(zip(history.problems, history.feedbacks), start=1)
    ]
    kept: list[str] = []
    size = 0
    for text in reversed(rounds):
        if kept and size + len(text) > limit:
            break
        kept.insert(0, text)
        size += len(text)
    dropped = len(rounds) - len(kept)
    if dropped:
        kept.insert(0, f"({dropped} earlier round{'s' if dropped > 1 else ''} left out to keep the prompt short)\n")
    return "\n".join(kept)


class Reviser:
    """ViLaIn-REVISE: re-prompts the model with the failure feedback and reads back a complete revised problem."""

    def __init__(self, speaker: Speaker, domain: Domain, *, retries: int = 2, style: str = "project") -> None:
        self.speaker = speaker
        self.domain = domain
        self.retries = retries
        self.style = style  # "authors": reasoning first, the actions as PDDL, the last (define ...) block read

    def templates(self, history: History) -> tuple[str, ...]:
        """The templates its messages are made from (for the call records)."""
        rounds = ("reviser_round",) if history.problems else ()
        return (("reviser_authors",) if self.style == "authors" else ("reviser_system", "reviser")) + rounds

    def _problem(self, text: str) -> str:
        """The problem of an answer: all of it (project), or its last complete (define ...) block (authors)."""
        return last_block(text, "define") if self.style == "authors" else text

    def prompt(
        self, instruction: str, knowledge: DomainKnowledge, initial_problem: str, feedback: Feedback, history: History
    ) -> str:
        rounds = render_rounds(history, "reviser_round", lambda text: text.strip())
        authors = self.style == "authors"
        return render(
            "reviser_authors" if authors else "reviser",
            instruction=instruction.strip(),
            types=describe_types(self.domain),
            predicates=describe_predicates(self.domain, knowledge),
            actions=actions_as_pddl(self.domain) if authors else describe_actions(self.domain, knowledge),
            first_problem=clip(initial_problem.strip(), what="problem"),
            rounds=rounds or "(none: this is the first revision)",
            feedback=clip(feedback.render(), what="feedback"),
        )

    def revise(
        self,
        instruction: str,
        knowledge: DomainKnowledge,
        initial_problem: str,
        feedback: Feedback,
        history: History,
        ledger: CallLedger,
    ) -> Proposal:
        """The revised problem (its calls are in `ledger`; the caller adds them and the context)."""
        messages = [ChatMessage.user(self.prompt(instruction, knowledge, initial_problem, feedback, history))]
        if self.style == "project":  # the authors ask in one user turn
            messages.insert(0, ChatMessage.system(render("reviser_system")))
        exchange = converse(
            self.speaker,
            PURPOSE,
            messages,
            lambda text: parse_problem_answer(self._problem(text), self.domain),
            ledger,
            expected=EXPECTED_AUTHORS if self.style == "authors" else EXPECTED,
            retries=self.retries,
            templates=self.templates(history),
        )
        if exchange.value is None:
            error = exchange.error
            return Proposal(
                problem_text=_best_text(exchange.answer, error, self._problem),
                error=f"reviser: {error}" if error else "reviser: no answer",
                notes=(f"reviser: no usable revision after {exchange.rounds} rounds",),
            )
        text = write_problem(exchange.value)
        notes = [f"reviser: revised problem accepted (answer round {exchange.rounds})"]
        previous = parse_problem(history.problems[-1] if history.problems else initial_problem, self.domain).problem
        if previous is not None and write_problem(previous) == text:
            notes.append("reviser: the revision is identical to the problem it revises")
        return Proposal(problem_text=text, notes=tuple(notes))


def _best_text(answer: str, error: AnswerError | None, extract: Callable[[str], str]) -> str:
    if len(answer) > MAX_ANSWER_CHARS:  # kept as a comment: it is shown again in every later round
        return f"; {shown_answer(answer, 'answer from the reviser')}\n"
    if error is not None and error.section is not None:
        return error.section
    try:
        return strip_fences(extract(answer))
    except AnswerError:
        return answer
