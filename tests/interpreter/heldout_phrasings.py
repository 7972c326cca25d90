"""Held-out phrasings: how people ask for the benchmark's tasks, written apart from the reader.

These families were written before the semantic reader was tuned, from how a person talks to a
kitchen robot, not from the reader's vocabulary or the corpus templates
(vilain_tamp.interpreter.rules.phrasing). The reader's own tests and examples never use them; only
test_reading_heldout.py reads them, and reports the share read right, refused and misread.
Do not edit a family to make it pass: a family that fails is a finding.

Measured: the first run against the finished reader read 1181 of 1214 right (97.3%), refused 33,
misread none. The refusals were one family ("Hi robot, when you get a chance, please ...": the
commas left around removed politeness made an empty clause) and "do the same with ..."; the
first was a bug of the reader's, fixed afterwards (greetings with commas are now in the corpus
too), which makes that family no longer held out: 1212 of 1214 (99.8%), 2 refused, 0 misread.

Slots: {food} the goal's food, {place} its target (both without article), {on} "in" for a bowl
and "on" otherwise, {food2}/{place2}/{on2} the second food of a two-food task, {obstacle} what
stands on the target now, {spare} another item of the scene that the task leaves alone, {side}
"left" or "right": where the target plate appears in the camera image. A family applies only to
the situations that have its slots.
"""

from __future__ import annotations

#: kind -> family name -> template
HELD_OUT: dict[str, dict[str, str]] = {
    "move": {
        "bare-please": "The {food} {on} the {place}, please.",
        "could-you-get": "Could you get the {food} onto the {place} for me?",
        "need-moved": "I need the {food} moved over to the {place}.",
        "should-really": "The {food} should really be {on} the {place}.",
        "mind-putting": "Would you mind putting the {food} {on} the {place}?",
        "goes-on": "The {food} goes {on} the {place}.",
        "belongs": "The {food} belongs {on} the {place}.",
        "lets-have": "Let's have the {food} {on} the {place}.",
        "grab-and-set": "Grab the {food} and set it down {on} the {place}.",
        "return": "Return the {food} to the {place}.",
        "take-over": "Take the {food} over to the {place}, thanks.",
        "want-there": "I want the {food} {on} the {place}.",
        "can-go": "Can the {food} go {on} the {place}, please?",
        "place-it": "Pick the {food} up and place it {on} the {place}.",
        "where-wanted": "The {place} is where I want the {food}.",
        "polite-long": "Hi robot, when you get a chance, please move the {food} to the {place}. Thank you!",
        "on-the-side": "Put the {food} on the {side} plate.",
        "on-the-side-post": "Move the {food} to the plate on the {side}.",
        "side-hand": "Place the {food} on the {side}-hand plate please.",
        "make-sure": "Make sure the {food} ends up {on} the {place}.",
    },
    "obstacle": {
        "make-room": "Make room {on} the {place} and put the {food} there.",
        "clear-first": "Clear the {place} first, then put the {food} {on} it.",
        "clear-if-needed": "Clear the {place} if needed, then put the {food} {on} it.",
        "in-the-way": "The {obstacle} is in the way; I still want the {food} {on} the {place}.",
        "there-is": "There is a {obstacle} {on} the {place}; I'd like the {food} placed there anyway.",
        "move-out-of-way": "Move the {obstacle} out of the way and put the {food} {on} the {place}.",
        "free-up": "Free up the {place} and then place the {food} {on} it.",
    },
    "keep": {
        "leave-it": "Put the {food} {on} the {place} but leave the {spare} where it is.",
        "dont-touch": "Move the {food} to the {place}, and don't touch the {spare}.",
        "without-moving": "Without moving the {spare}, put the {food} {on} the {place}.",
        "leaving-alone": "Put the {food} {on} the {place}, leaving the {spare} alone.",
        "stays": "The {spare} stays where it is; the {food} goes {on} the {place}.",
    },
    "one-arm": {
        "one-arm-only": "Using just one arm, put the {food} {on} the {place}.",
        "only-one-robot": "Only use one robot: move the {food} to the {place}.",
        "single-hand": "Put the {food} {on} the {place} with a single arm.",
    },
    "slice": {
        "cut-up": "Could you cut up the {food}?",
        "need-sliced": "I need the {food} sliced.",
        "slice-up-for-me": "Slice up the {food} for me, please.",
        "needs-slicing": "The {food} needs slicing.",
        "into-pieces": "Chop the {food} into pieces, please.",
        "lets-cut": "Let's get the {food} cut.",
        "slices-please": "{Food} slices, please.",
        "should-be-cut": "The {food} should be cut into slices.",
        "go-ahead": "Go ahead and slice the {food}.",
    },
    "serve": {
        "pieces-on": "Slice the {food}, then put the pieces {on} the {place}.",
        "sliced-on": "I'd like sliced {food} {on} the {place}.",
        "serve-slices": "Serve some {food} slices {on} the {place}.",
        "once-cut": "Once the {food} is cut, serve it {on} the {place}.",
        "after-slicing": "After slicing the {food}, serve it {on} the {place}.",
        "participle": "Serve the {food}, sliced, {on} the {place}.",
        "slices-of": "Put slices of {food} {on} the {place}.",
        "before-serving": "Before serving the {food} {on} the {place}, slice it.",
        "cut-and-arrange": "Cut the {food} and put the slices {on} the {place}, please.",
        "get-it-sliced": "Could I get the {food} sliced and served {on} the {place}?",
        "end-up-sliced": "The {food} should end up sliced {on} the {place}.",
        "bare-slices": "{Food} slices {on} the {place}, please.",
        "first-then": "First slice the {food}; then serve it {on} the {place}.",
    },
    "serve2": {
        "semicolon": "Slice the {food} and the {food2}; the {food} goes {on} the {place} and the {food2} {on2} the {place2}.",
        "two-clauses": "Cut the {food} and serve it {on} the {place}, then cut the {food2} and serve it {on2} the {place2}.",
        "respectively": "Slice the {food} and serve it {on} the {place}; do the same with the {food2}, but {on2} the {place2}.",
    },
    "together": {
        "both-together": "Cut both the {food} and the {food2}, then serve them together {on} the {place}.",
        "slices-in": "{Food} and {food2} slices {on} the {place}, please.",
        "all-in": "Slice the {food} and the {food2} and put all the pieces {on} the {place}.",
    },
}
