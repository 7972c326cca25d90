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
    "go-ahead": "Go ahead and {s}.",
    "when-you-can": "When you can, {s}, thank you.",
    "aside": "{S} (thanks!).",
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
        "bring-over": ("request", "bring {item} over to {place}"),
        "transfer": ("request", "transfer {item} to {place}"),
        "carry": ("request", "carry {item} to {place}"),
        "return-to": ("request", "return {item} to {place}"),
        "pop": ("request", "pop {item} {onto} {place}"),
        "get-onto": ("request", "get {item} {onto} {place}"),
        "pick-then-put": ("request", "pick up {item} and put it {on} {place}"),
        "take-and-set": ("request", "take {item} and set it {on} {place}"),
        "grab-then-place": ("request", "grab {item}, then place it {on} {place}"),
        "fronted-place": ("sentence", "{on} {place}, put {item}"),
        "should-go": ("sentence", "{Item} should go {on} {place}"),
        "belongs": ("sentence", "{Item} belongs {on} {place}"),
        "goes": ("sentence", "{Item} goes {on} {place}"),
        "id-like": ("sentence", "I'd like {item} {on} {place}"),
        "want-moved": ("sentence", "I want {item} moved to {place}"),
        "end-up": ("sentence", "{Item} needs to end up {on} {place}"),
        "hold": ("sentence", "{Place} should hold {item}"),
        "cleft": ("sentence", "{Place} is where {item} goes"),
        "bare-on": ("sentence", "{Item} {on} {place}"),
        "bare-to": ("sentence", "{Item} to {place}"),
        "make-sure": ("sentence", "Make sure {item} is {on} {place}"),
        "could-it-go": ("sentence", "Could {item} go {on} {place}?"),
        "passive": ("sentence", "{Item} must be placed {on} {place}"),
    },
    "obstacle": {
        "clear-then": ("request", "clear {place}, then put {item} {on} it"),
        "make-room-there": ("request", "make room {on} {place} and put {item} there"),
        "room-for": ("request", "make some room {on} {place} for {item}"),
        "take-off": ("request", "take {obstacle} off {place} and place {item} there"),
        "out-of-way": ("request", "move {obstacle} out of the way, then put {item} {on} {place}"),
        "clear-if-needed": ("request", "put {item} {on} {place}, clearing {place} first if necessary"),
        "there-is": ("sentence", "There is {an_obstacle} {on} {place}; put {item} there anyway"),
        "statement": ("sentence", "{Obstacle} is {on} {place}, but I want {item} there"),
        "even-though": ("sentence", "Clear {place} if it is occupied and put {item} {on} it"),
    },
    "keep": {
        "leave-where": ("request", "put {item} {on} {place} and leave {spare} where it is"),
        "without-moving": ("request", "move {item} to {place} without moving {spare}"),
        "do-not-move": ("request", "put {item} {on} {place}, but do not move {spare}"),
        "leave-alone-first": ("request", "leave {spare} alone and put {item} {on} {place}"),
        "keep-in-place": ("request", "keep {spare} in place and bring {item} to {place}"),
        "stays": ("sentence", "{Item} goes {on} {place}; {spare} stays where it is"),
        "dont-touch": ("sentence", "Don't touch {spare}, just put {item} {on} {place}"),
    },
    "one-arm": {
        "with-one-arm": ("request", "put {item} {on} {place} with one arm"),
        "using-only": ("sentence", "Using only one arm, move {item} to {place}"),
        "single-arm": ("sentence", "With a single arm, place {item} {onto} {place}"),
        "one-handed": ("request", "move {item} to {place} one-handed"),
        "just-one-robot": ("request", "use just one robot to put {item} {on} {place}"),
    },
    "slice": {
        "slice": ("request", "slice {food}"),
        "cut-into-slices": ("request", "cut {food} into slices"),
        "chop-up": ("request", "chop up {food}"),
        "cut-up": ("request", "cut {food} up"),
        "dice": ("request", "dice {food}"),
        "thin-pieces": ("request", "cut {food} into thin pieces"),
        "on-the-board": ("request", "slice {food} on the cutting board"),
        "with-the-knife": ("request", "slice {food} with the knife"),
        "should-be": ("sentence", "{Food} should be sliced"),
        "id-like-sliced": ("sentence", "I'd like {food} sliced"),
        "needs-slicing": ("sentence", "{Food} needs slicing"),
        "get-cut": ("sentence", "Get {food} cut into pieces"),
        "have-sliced": ("sentence", "Have {food} sliced"),
        "bare-slices": ("sentence", "{Food} slices"),
        "chopped": ("sentence", "I need {food} chopped"),
    },
    "serve": {
        "and-serve-it": ("request", "slice {food} and serve it {on} {place}"),
        "then-slices": ("request", "cut {food}, then put the slices {on} {place}"),
        "after-that": ("sentence", "Slice {food}; after that, place the pieces {on} {place}"),
        "first-then": ("sentence", "First cut {food}, then serve them {on} {place}"),
        "after-slicing": ("sentence", "After slicing {food}, put it {on} {place}"),
        "once-sliced": ("sentence", "Once {food} is sliced, serve it {on} {place}"),
        "postposed-once": ("sentence", "Serve {food} {on} {place} once it is sliced"),
        "before-serving": ("sentence", "Before serving {food} {on} {place}, cut it into slices"),
        "compound": ("request", "serve {food} slices {on} {place}"),
        "sliced-adjective": ("request", "serve sliced {food_word} {on} {place}"),
        "slices-of": ("request", "put slices of {food} {on} {place}"),
        "slice-and-serve": ("request", "slice and serve {food} {on} {place}"),
        "participle": ("request", "serve {food}, sliced, {on} {place}"),
        "sliced-and-served": ("sentence", "I'd like {food} sliced and served {on} {place}"),
        "should-be-served": ("sentence", "{Food} should be sliced and then served {on} {place}"),
        "place-holds-slices": ("sentence", "{Place} should hold the {food_word} slices"),
        "bare-sliced": ("sentence", "Sliced {food_word} {on} {place}"),
        "arrange": ("request", "chop {food} and arrange the pieces {on} {place}"),
    },
    "serve2": {
        "two-clauses": ("request", "slice {food} and serve it {on} {place}, and slice {food2} and serve it {on2} "
                                   "{place2}"),
        "ellipsis": ("request", "slice {food} and {food2}, then serve {food} {on} {place} and {food2} {on2} {place2}"),
        "semicolon": ("sentence", "Cut {food} and {food2}; {food} goes {on} {place} and {food2} {on2} {place2}"),
        "two-sentences": ("sentence", "Slice {food} and put the slices {on} {place}. Then slice {food2} and serve it "
                                      "{on2} {place2}"),
    },
    "together": {
        "serve-them": ("request", "slice {food} and {food2} and serve them together {on} {place}"),
        "all-the-slices": ("request", "cut both {food} and {food2}, then put all the slices {on} {place}"),
        "slices-of-both": ("request", "serve slices of {food} and {food2} {on} {place}"),
        "serve-both": ("sentence", "Chop {food} and {food2}; serve both {on} {place}"),
        "bare-slices": ("sentence", "{Food_word} and {food2_word} slices {on} {place}"),
    },
}
