"""Template families of the phrasing corpus: several ways to ask for each kind of task.

A family is one way of saying a task; "request" families are imperatives, wrapped in politeness
(`WRAPPERS`: "Please ...", "Could you ...?", "..., thanks."); "sentence" families are whole
sentences (declaratives, bare requests, several clauses with order words) that take only the
light endings of `ENDINGS`. Slots: {item}/{food} the goal's item and {place} its target, each a
reference with its article (referring.py), {on} "in" for a bowl and "on" otherwise ({onto}
"into"/"onto"), {food2}/{place2}/{on2} a second food and its target, {obstacle} what stands on the
target now, {spare} an item the task leaves where it is. These families are the reader's own
examples; the held-out check (tests/interpreter/heldout_phrasings.py) uses other families.
"""

from __future__ import annotations

__all__ = ["FAMILIES", "WRAPPERS", "ENDINGS"]

#: request wrappers: {s} the request, {S} capitalised
WRAPPERS: dict[str, str] = {
    "plain": "{S}.",
    "please": "Please {s}.",
    "please-after": "{S}, please.",
    "could-you": "Could you {s}?",
    "would-you": "Would you please {s}?",
    "can-you": "Can you {s} for me?",
    "need-you": "I need you to {s}.",
    "kindly": "Kindly {s}.",
    "address": "Robot, {s}.",
    "now": "Now, {s}.",
    "when-you-can": "When you can, {s}, thank you.",
    "aside": "{S} (thanks!).",
    "greeting": "Hey robot, could you, please, {s}?",
}
#: sentence endings: {S} the sentence
ENDINGS: dict[str, str] = {"plain": "{S}.", "please": "{S}, please.", "thanks": "{S}, thanks!"}

#: kind -> family -> ("request" | "sentence", template)
FAMILIES: dict[str, dict[str, tuple[str, str]]] = {
    "move": {
        "put": ("request", "put {item} {on} {place}"),
        "place-onto": ("request", "place {item} {onto} {place}"),
        "move-to": ("request", "move {item} to {place}"),
        "set-down": ("request", "set {item} down {on} {place}"),
        "bring": ("request", "bring {item} to {place}"),
        "across": ("request", "carry {item} across to {place}"),
        "transfer": ("request", "transfer {item} to {place}"),
        "take-back": ("request", "take {item} back to {place}"),
        "pop": ("request", "pop {item} {onto} {place}"),
        "get-onto": ("request", "get {item} {onto} {place}"),
        "lift-and-set": ("request", "lift {item} and set it down {on} {place}"),
        "fetch-and-lay": ("request", "fetch {item} and lay it {on} {place}"),
        "grab-then-drop": ("request", "grab {item}; then drop it {onto} {place}"),
        "fronted-place": ("sentence", "{on} {place}, put {item}"),
        "should-go": ("sentence", "{Item} should go {on} {place}"),
        "cleft-belongs": ("sentence", "{Place} is where {item} belongs"),
        "id-like": ("sentence", "I'd like {item} {on} {place}"),
        "want-moved": ("sentence", "I want {item} moved to {place}"),
        "end-up": ("sentence", "{Item} needs to end up {on} {place}"),
        "hold": ("sentence", "{Place} should hold {item}"),
        "cleft": ("sentence", "{Place} is where {item} goes"),
        "bare-on": ("sentence", "{Item} {on} {place}"),
        "bare-to": ("sentence", "{Item} to {place}"),
        "ensure": ("sentence", "Ensure {item} is {on} {place}"),
        "could-it-be-moved": ("sentence", "Could {item} be moved to {place}?"),
        "passive": ("sentence", "{Item} must be placed {on} {place}"),
    },
    "obstacle": {
        "empty-then": ("request", "empty {place} and then place {item} {on} it"),
        "make-space": ("request", "make space {on} {place}, then put {item} there"),
        "room-for": ("request", "make some room {on} {place} for {item}"),
        "take-off": ("request", "take {obstacle} off {place} and place {item} there"),
        "out-of-way": ("request", "get {obstacle} out of the way, then set {item} {on} {place}"),
        "clear-if-needed": ("request", "put {item} {on} {place}, clearing {place} first if necessary"),
        "already-has": ("sentence", "{Place} already has {obstacle} on it; put {item} there anyway"),
        "there-is": ("sentence", "There is already {an_obstacle} {on} {place}, but {item} goes there"),
        "statement": ("sentence", "{Obstacle} is {on} {place}, but I want {item} there"),
        "even-though": ("sentence", "Clear {place} if it is occupied and put {item} {on} it"),
    },
    "keep": {
        "keep-its-place": ("request", "move {item} to {place} and keep {spare} in its place"),
        "without-touching": ("request", "put {item} {on} {place} without touching {spare}"),
        "do-not-move": ("request", "put {item} {on} {place}, but do not move {spare}"),
        "leave-alone-first": ("request", "leave {spare} alone and put {item} {on} {place}"),
        "keep-in-place": ("request", "keep {spare} in place and bring {item} to {place}"),
        "remain": ("sentence", "{Spare} must remain where it is, and {item} should go {on} {place}"),
                "do-not-disturb": ("sentence", "Do not disturb {spare}; put {item} {on} {place}"),
    },
    "one-arm": {
        "with-one-arm": ("request", "put {item} {on} {place} with one arm"),
        "only-use": ("sentence", "Only use a single arm and move {item} to {place}"),
        "single-handed": ("sentence", "Single-handed, place {item} {onto} {place}"),
        "one-handed": ("request", "move {item} to {place} one-handed"),
        "robot-only": ("request", "put {item} {on} {place} using one robot only"),
    },
    "slice": {
        "slice": ("request", "slice {food}"),
        "cut-into-slices": ("request", "cut {food} into slices"),
        "chop-up": ("request", "chop up {food}"),
        "cut-up": ("request", "cut {food} up"),
        "dice": ("request", "dice {food}"),
        "thin-rounds": ("request", "slice {food} into thin rounds"),
        "on-the-board": ("request", "slice {food} on the cutting board"),
        "with-the-knife": ("request", "slice {food} with the knife"),
        "ought-to": ("sentence", "{Food} ought to be sliced"),
        "id-like-sliced": ("sentence", "I'd like {food} sliced"),
        "still-needs": ("sentence", "{Food} still needs to be sliced"),
        "get-halved": ("sentence", "Try to get {food} cut into halves"),
        "have-sliced": ("sentence", "Have {food} sliced"),
        "some-slices": ("sentence", "Some {food_word} slices"),
        "has-to": ("sentence", "{Food} has to be chopped"),
    },
    "serve": {
        "and-serve-it": ("request", "slice {food} and serve it {on} {place}"),
        "next-transfer": ("request", "cut {food}; next, transfer the slices to {place}"),
        "after-that": ("sentence", "Slice {food}; after that, place the pieces {on} {place}"),
        "to-start": ("sentence", "To start, slice {food}. Afterwards, serve it {on} {place}"),
        "after-you-have": ("sentence", "After you have cut {food}, place it {on} {place}"),
        "as-soon-as": ("sentence", "As soon as {food} is chopped, move it to {place}"),
        "postposed-once": ("sentence", "Serve {food} {on} {place} once it is sliced"),
        "before-you-put": ("sentence", "Before you put {food} {on} {place}, slice it"),
        "compound": ("request", "put the {food_word} slices {on} {place}"),
        "sliced-adjective": ("request", "serve sliced {food_word} {on} {place}"),
        "some-slices-of": ("request", "serve some slices of {food} {on} {place}"),
        "slice-and-serve": ("request", "slice and serve {food} {on} {place}"),
        "participle-last": ("request", "place {food} {onto} {place}, sliced"),
        "should-be-served": ("sentence", "{Food} should be sliced and then served {on} {place}"),
        "place-holds-slices": ("sentence", "{Place} should hold the {food_word} slices"),
        "bare-sliced": ("sentence", "Sliced {food_word} {on} {place}"),
        "arrange": ("request", "chop {food} and arrange the pieces {on} {place}"),
    },
    "serve2": {
        "two-clauses": ("request", "slice {food} and serve it {on} {place}, and slice {food2} and serve it {on2} "
                                   "{place2}"),
        "ellipsis": ("request", "slice {food} and {food2}, then serve {food} {on} {place} and {food2} {on2} {place2}"),
        "semicolon": ("sentence", "Cut {food} and {food2}; {food} should go {on} {place}, {food2} {on2} {place2}"),
        "two-sentences": ("sentence", "Slice {food} and put the slices {on} {place}. Then slice {food2} and serve it "
                                      "{on2} {place2}"),
    },
    "together": {
        "serve-them": ("request", "slice {food} and {food2} and serve them together {on} {place}"),
        "as-well-as": ("request", "slice {food} as well as {food2}, then put all the slices {on} {place}"),
        "slices-of-both": ("request", "serve slices of {food} and {food2} {on} {place}"),
        "serve-both": ("sentence", "Chop {food} and {food2}; serve both {on} {place}"),
        "wish-slices": ("sentence", "I'd like {food_word} and {food2_word} slices {on} {place}"),
    },
}
