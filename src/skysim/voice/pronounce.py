"""Planner words the pocketsphinx US-English dictionary lacks, and how each is handled.

`PHONES`: spoken words with no dictionary entry, given CMU phones (stress-free ARPAbet, as
the wheel's ``cmudict-en-us.dict``). `WRITTEN_ONLY`: forms people type but never say
(abbreviations, apostrophe-less spellings, internal tokens), each with the spoken word
that covers it ("" when none); they are left out of the recogniser's vocabulary.
``tests/voice/test_vocabulary.py`` fails when a planner word falls in neither table.
"""

from __future__ import annotations

PHONES: dict[str, str] = {
    "anticlockwise": "AE N T IY K L AA K W AY Z",
    "astern": "AH S T ER N",
    "centred": "S EH N T ER D",
    "centroid": "S EH N T R OY D",
    "circumradius": "S ER K AH M R EY D IY AH S",
    "copters": "K AA P T ER Z",
    "crazyflies": "K R EY Z IY F L AY Z",
    "cubical": "K Y UW B IH K AH L",
    "decagon": "D EH K AH G AA N",
    "dodecagon": "D OW D EH K AH G AA N",
    "dodecahedron": "D OW D EH K AH HH IY D R AH N",
    "eastwards": "IY S T W ER D Z",
    "enneagon": "EH N IY AH G AA N",
    "equilateral": "IY K W AH L AE T ER AH L",
    "formation's": "F AO R M EY SH AH N Z",
    "gon": "G AA N",
    "hendecagon": "HH EH N D EH K AH G AA N",
    "heptagon": "HH EH P T AH G AA N",
    "icosahedron": "AY K OW S AH HH IY D R AH N",
    "leftwards": "L EH F T W ER D Z",
    "manoeuvre": "M AH N UW V ER",
    "nonagon": "N AA N AH G AA N",
    "northwards": "N AO R TH W ER D Z",
    "nought": "N AO T",
    "organise": "AO R G AH N AY Z",
    "parallelogram": "P EH R AH L EH L AH G R AE M",
    "pulsate": "P AH L S EY T",
    "pentagram": "P EH N T AH G R AE M",
    "quadcopters": "K W AA D K AA P T ER Z",
    "quadrotors": "K W AA D R OW T ER Z",
    "radian": "R EY D IY AH N",
    "radians": "R EY D IY AH N Z",
    "radii": "R EY D IY AY",
    "rearward": "R IH R W ER D",
    "resize": "R IY S AY Z",
    "rhombus": "R AA M B AH S",
    "rightwards": "R AY T W ER D Z",
    "semicircle": "S EH M IY S ER K AH L",
    "septagon": "S EH P T AH G AA N",
    "southwards": "S AW TH W ER D Z",
    "torus": "T AO R AH S",
    "trapezoid": "T R AE P AH Z OY D",
    "widdershins": "W IH D ER SH IH N Z",
    "xmas": "K R IH S M AH S",
}

WRITTEN_ONLY: dict[str, str] = {
    "'": "", "alts": "altitudes", "approx": "approximately", "ccw": "counterclockwise",
    "cm": "centimeters", "cols": "columns", "cw": "clockwise", "deg": "degrees",
    "ft": "feet", "fwd": "forward", "mtr": "meter", "pls": "please", "plz": "please",
    "rtb": "", "rth": "", "rtl": "", "sq": "square", "yd": "yard", "yall": "",
    "uav": "", "uavs": "", "inf": "", "threedim": "three d", "km": "kilometers",
    "mins": "minutes", "secs": "seconds",
    "couldnt": "couldn't", "didnt": "didn't", "doesnt": "doesn't", "dont": "don't",
    "isnt": "isn't", "mustnt": "mustn't", "neednt": "needn't", "shouldnt": "shouldn't",
    "wouldnt": "wouldn't",
    "xy": "x y", "xz": "x z", "yx": "y x", "yz": "y z", "zx": "z x", "zy": "z y",
}
