"""Word tables of the offline planner: shapes, units, number words, roles, directions, verbs.

Everything the parser recognises is listed here, so adding a synonym is a one-line change.
Multi-word entries are space-separated lower-case words, matched token by token.
"""

from __future__ import annotations

import math

# ---------------------------------------------------------------- numbers
SMALL_NUMBERS = {
    "zero": 0, "nought": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5,
    "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12,
    "thirteen": 13, "fourteen": 14, "fifteen": 15, "sixteen": 16, "seventeen": 17,
    "eighteen": 18, "nineteen": 19,
}
TENS = {
    "twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70,
    "eighty": 80, "ninety": 90,
}
SCALES = {"dozen": 12, "hundred": 100, "thousand": 1000}
FRACTIONS = {"half": 0.5, "quarter": 0.25, "third": 1 / 3, "thirds": 1 / 3,
             "quarters": 0.25}
CONSTANTS = {"pi": math.pi}

# ---------------------------------------------------------------- units
# unit word -> (dimension, factor to SI: metres, degrees, turns or a ratio)
UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0), "meter": ("length", 1.0), "meters": ("length", 1.0),
    "metre": ("length", 1.0), "metres": ("length", 1.0), "mtr": ("length", 1.0),
    "cm": ("length", 0.01), "centimeter": ("length", 0.01), "centimeters": ("length", 0.01),
    "centimetre": ("length", 0.01), "centimetres": ("length", 0.01),
    "mm": ("length", 0.001), "millimeter": ("length", 0.001),
    "millimeters": ("length", 0.001), "millimetre": ("length", 0.001),
    "millimetres": ("length", 0.001),
    "ft": ("length", 0.3048), "foot": ("length", 0.3048), "feet": ("length", 0.3048),
    "inch": ("length", 0.0254), "inches": ("length", 0.0254),
    "yard": ("length", 0.9144), "yards": ("length", 0.9144), "yd": ("length", 0.9144),
    "deg": ("angle", 1.0), "degree": ("angle", 1.0), "degrees": ("angle", 1.0),
    "rad": ("angle", 180.0 / math.pi), "radian": ("angle", 180.0 / math.pi),
    "radians": ("angle", 180.0 / math.pi),
    "turn": ("turn", 1.0), "turns": ("turn", 1.0),
    "revolution": ("turn", 1.0), "revolutions": ("turn", 1.0),
    "%": ("percent", 0.01), "percent": ("percent", 0.01),
    "s": ("time", 1.0), "sec": ("time", 1.0), "secs": ("time", 1.0), "second": ("time", 1.0),
    "seconds": ("time", 1.0), "min": ("time", 60.0), "mins": ("time", 60.0),
    "minute": ("time", 60.0), "minutes": ("time", 60.0),
}
# "a metre", "an inch": the article counts as one (only for spelled-out unit words)
ARTICLE_UNITS = {"meter", "metre", "foot", "yard", "inch", "centimeter", "centimetre",
                 "turn", "revolution", "degree", "radian", "second", "minute"}

# ---------------------------------------------------------------- shapes
# phrase -> canonical shape; longer phrases win over shorter ones
SHAPE_WORDS: dict[str, str] = {
    "christmas tree": "tree", "xmas tree": "tree", "fir tree": "tree", "pine tree": "tree",
    "tree": "tree", "cone": "tree", "conical": "tree",
    "pyramid": "pyramid", "pyramidal": "pyramid",
    "helix": "helix", "helical": "helix", "spiral": "helix", "corkscrew": "helix",
    "coil": "helix",
    "cube": "cube", "cubic": "cube", "cubical": "cube", "box": "cube",
    "sphere": "sphere", "spherical": "sphere", "ball": "sphere", "globe": "sphere",
    "grid": "grid", "lattice": "grid", "matrix": "grid", "array": "grid",
    "checkerboard": "grid",
    "star": "star", "pentagram": "star",
    "polygon": "polygon", "gon": "polygon", "pentagon": "polygon", "hexagon": "polygon",
    "heptagon": "polygon", "septagon": "polygon", "octagon": "polygon", "nonagon": "polygon",
    "enneagon": "polygon", "decagon": "polygon", "hendecagon": "polygon",
    "dodecagon": "polygon",
    "v": "v", "v formation": "v", "v shape": "v", "wedge": "v", "chevron": "v",
    "line": "line", "line up": "line", "straight line": "line", "circle up": "circle",
    "wall": "grid", "row": "line",
    "single file": "line",
    "linear": "line",
    "triangle": "triangle", "triangular": "triangle",
    "square": "square", "sq": "square",
    "circle": "circle", "ring": "circle", "circular": "circle",
    "rectangle": "rectangle", "rectangular": "rectangle", "oblong": "rectangle",
    "ellipse": "ellipse", "oval": "ellipse", "elliptical": "ellipse",
    "concentric rings": "rings", "concentric circles": "rings", "rings": "rings",
    "concentric": "rings", "circles": "rings",
    "arc": "arc", "semicircle": "arc", "half circle": "arc", "semi circle": "arc",
    "heart": "heart", "letter": "letter", "letters": "letter", "digit": "letter",
    "digits": "letter", "cylinder": "cylinder", "cylindrical": "cylinder",
    "torus": "torus", "donut": "torus", "doughnut": "torus", "tetrahedron": "tetrahedron",
    "tetrahedral": "tetrahedron", "octahedron": "octahedron", "octahedral": "octahedron",
    "column": "line", "staircase": "line", "stairs": "line", "number": "letter",
    "word": "letter", "spell": "letter",
}
# Adjectives that say nothing beyond the shape itself ("a regular hexagon").
SHAPE_ADJECTIVES = {"regular", "equilateral", "perfect", "even", "evenly", "uniform",
                    "uniformly", "neat", "nice", "proper", "symmetric", "symmetrical",
                    "spaced", "distributed"}
# Size adjectives for a new shape with no size given -> ``FormationSpec.size``
# (``skysim.formations.sizing.SIZE_WORDS`` says what each means); None: the default size.
SIZE_ADJECTIVES = {
    "as big as possible": "huge", "as large as possible": "huge", "as wide as possible": "huge",
    "as small as possible": "small", "as tight as possible": "small",
    "huge": "huge", "giant": "huge", "enormous": "huge", "massive": "huge", "gigantic": "huge",
    "biggest": "huge", "largest": "huge", "big": "big", "large": "big", "wide": "big",
    "broad": "big", "roomy": "big", "spacious": "big", "small": "small", "little": "small",
    "tiny": "small", "tight": "small", "compact": "small", "smallest": "small",
    "narrow": "small", "mini": "small", "medium": None, "normal": None, "standard": None,
    "default": None, "average": None,
}
# When a command names several shapes ("square pyramid", "square grid"), the first here wins.
SHAPE_PRIORITY = ("tree", "pyramid", "helix", "torus", "cylinder", "tetrahedron", "octahedron",
                  "cube", "sphere", "grid", "star", "polygon", "rings", "rectangle", "ellipse",
                  "heart", "letter", "arc", "v", "line", "triangle", "square", "circle")
POLYGON_SIDES = {"pentagon": 5, "hexagon": 6, "heptagon": 7, "septagon": 7, "octagon": 8,
                 "nonagon": 9, "enneagon": 9, "decagon": 10, "hendecagon": 11,
                 "dodecagon": 12, "pentagram": 5}
TALL_SHAPES = {"tree", "pyramid", "helix", "cylinder"}
# Shape names the planner knows it cannot fly; refused with a pointer to what works.
UNSUPPORTED_SHAPES = {
    "dodecahedron", "icosahedron", "prism", "hemisphere", "dome", "smiley", "arrow", "cross",
    "crescent", "moon", "infinity",
    "sine", "zigzag", "rhombus", "diamond", "trapezoid", "parallelogram",
}

CUBE_MODES = {
    "vertices": "vertices", "vertex": "vertices", "corners": "vertices", "corner": "vertices",
    "surface": "surface", "hollow": "surface", "shell": "surface", "faces": "surface",
    "lattice": "lattice", "filled": "lattice", "solid": "lattice", "full": "lattice",
    "packed": "lattice", "volume": "lattice",
}

# ---------------------------------------------------------------- parameters
# Words that label the quantity right after them ("radius of 2 m", "spacing 1 m").
PREFIX_ROLES: dict[str, str] = {
    "inner radius": "inner_radius", "outer radius": "outer_radius",
    "tube radius": "minor_radius", "minor radius": "minor_radius", "major radius": "radius",
    "depth": "depth", "base radius": "base_radius", "base width": "base", "base side": "base",
    "side length": "side", "edge length": "side", "side lengths": "side",
    "flight level": "altitude", "distance between": "spacing", "opening angle": "angle",
    "radius": "radius", "radii": "radius", "r": "radius", "h": "altitude", "alt": "altitude",
    "ring radius": "radius", "rad": "radius", "circumradius": "radius",
    "bottom row": "bottom", "bottom face": "bottom", "bottom layer": "bottom",
    "lowest layer": "bottom", "lowest row": "bottom", "lowest point": "bottom",
    "lowest drone": "bottom", "bottom": "bottom", "lowest": "bottom",
    "centre": "altitude", "center": "altitude", "center alt": "altitude",
    "centre alt": "altitude", "center height": "altitude", "centre height": "altitude",
    "inter drone spacing": "spacing", "drone spacing": "spacing",
    "inter agent distance": "spacing", "agent distance": "spacing",
    "diameter": "diameter", "width": "extent", "size": "extent", "span": "extent",
    "side": "side", "sides": "side", "edge": "side", "edges": "side",
    "spacing": "spacing", "spaced": "spacing", "gap": "spacing", "gaps": "spacing",
    "separation": "spacing", "interval": "spacing", "pitch": "spacing",
    "distance": "spacing",
    "length": "length", "base": "base",
    "height": "height", "altitude": "altitude", "elevation": "altitude",
    "angle": "angle", "opening": "angle",
    "tiers": "tiers", "levels": "tiers", "points": "points", "turns": "turns",
}
# Words that label the quantity right before them ("3 m across", "2 m apart", "3 m tall").
POSTFIX_ROLES: dict[str, str] = {
    "inner radius": "inner_radius", "outer radius": "outer_radius",
    "off the ground": "altitude", "above the ground": "altitude",
    "above ground level": "altitude", "above the ground level": "altitude",
    "off the deck": "altitude", "on a side": "side", "on each side": "side",
    "from the centre": "radius", "from the center": "radius", "gaps between": "spacing",
    "gap between": "spacing", "between drones": "spacing", "between each": "spacing",
    "above ground": "altitude", "above the floor": "altitude",
    "radius": "radius", "diameter": "diameter", "across": "extent", "wide": "extent",
    "width": "extent", "side": "side", "sides": "side", "edge": "side", "edges": "side",
    "apart": "spacing", "spacing": "spacing", "gap": "spacing", "between": "spacing",
    "gaps": "spacing", "pitch": "spacing", "per side": "side", "a side": "side",
    "intervals": "spacing", "interval": "spacing",
    "between rows and columns": "spacing", "between rows": "spacing",
    "between columns": "spacing", "from each neighbour": "spacing", "from each neighbor": "spacing",
    "from each other": "spacing", "from one another": "spacing",
    "between neighbours": "spacing", "between neighbors": "spacing",
    "separation": "spacing", "long": "length", "length": "length",
    "wide base": "base", "base": "base", "tall": "tall", "high": "height", "deep": "depth",
    "depth": "depth", "height": "height", "altitude": "altitude",
    "above": "altitude", "up": "altitude", "elevation": "altitude",
    "angle": "angle",
}
# Count nouns after a bare number ("5 points", "8-sided", "3 turns", "5 rows").
COUNT_NOUNS: dict[str, str] = {
    "points": "points", "point": "points", "pointed": "points", "arms": "points",
    "sides": "sides", "sided": "sides", "gon": "sides", "corners": "sides",
    "vertices": "sides",
    "turns": "turns", "turn": "turns", "loops": "turns", "revolutions": "turns",
    "tiers": "tiers", "tier": "tiers", "levels": "tiers", "layers": "tiers",
    "rows": "rows", "row": "rows", "columns": "cols", "column": "cols", "cols": "cols",
    "rings": "rings", "circles": "rings", "ring": "rings",
    "drones": "drones", "drone": "drones", "uavs": "drones", "agents": "drones",
    "quadrotors": "drones", "quadcopters": "drones", "copters": "drones",
}
# Words skipped between a label and its number ("radius of about 2 m").
FILLERS = {
    "of", "a", "an", "the", "with", "is", "=", ":", "about", "around", "roughly",
    "approximately", "approx", "in", "equal", "to", "set", "its", "their", "it", "be",
    "exactly", "just", "some", "total", "overall", "each", "every", "drones",
    "between", "them", "other", "~",
}
# Quantities labelled by nothing take this role by default (with a note).
DEFAULT_ROLE = {
    "circle": "radius", "sphere": "radius", "polygon": "radius", "star": "outer_radius",
    "helix": "radius", "cube": "side", "square": "side", "triangle": "side",
    "line": "length", "grid": "spacing", "tree": "height", "pyramid": "base",
    "v": "spacing", "rectangle": "length", "ellipse": "extent", "rings": "radius",
    "arc": "radius", "heart": "extent", "letter": "height", "cylinder": "radius",
    "torus": "radius", "tetrahedron": "side", "octahedron": "side",
}

# ---------------------------------------------------------------- placement
ORIGIN_PHRASES = (
    "centered at zero", "centred at zero", "centered on zero", "centred on zero",
    "centered at the origin", "centred at the origin", "centered on the origin",
    "centred on the origin", "at the origin", "around the origin", "about the origin",
    "on the origin", "around the center", "around the centre", "about the center",
    "about the centre", "to the origin", "to the centre", "to the center", "to the middle",
    "over the origin", "above the origin", "round the origin",
    "center is zero", "centre is zero", "center at zero", "centre at zero",
    "around the middle", "about the middle", "round the middle",
    "at the middle", "at the center", "at the centre", "in the center", "in the centre",
    "in the middle", "centered at the center", "centred at the centre", "around zero",
    "at zero", "centered", "centred", "on the center", "on the centre",
)
CENTRE_LEADS = ("centered at", "centred at", "centered on", "centred on", "center at",
                "centre at", "center", "centre", "around", "at", "about", "on", "to")
PLANES = {
    "vertical": "vertical", "vertically": "vertical", "upright": "vertical",
    "standing up": "vertical", "stood up": "vertical", "on its side": "vertical",
    "standing upright": "vertical", "standing": "vertical", "on its edge": "vertical",
    "vert": "vertical", "planar": "horizontal",
    "on edge": "vertical",
    "horizontal": "horizontal", "horizontally": "horizontal", "flat": "horizontal",
    "lying flat": "horizontal", "lying down": "horizontal",
}
AXIS_WORDS = {"x": "x", "y": "y", "z": "z"}

# ---------------------------------------------------------------- relative commands
DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "forward": (1, 0, 0), "forwards": (1, 0, 0), "ahead": (1, 0, 0), "front": (1, 0, 0),
    "advance": (1, 0, 0), "retreat": (-1, 0, 0), "rear": (-1, 0, 0), "fwd": (1, 0, 0),
    "back": (-1, 0, 0),
    "backward": (-1, 0, 0), "backwards": (-1, 0, 0),
    "reverse": (-1, 0, 0),
    "behind": (-1, 0, 0), "rearward": (-1, 0, 0),
    "left": (0, 1, 0), "leftward": (0, 1, 0), "leftwards": (0, 1, 0),
    "right": (0, -1, 0), "rightward": (0, -1, 0), "rightwards": (0, -1, 0),
    "up": (0, 0, 1), "upward": (0, 0, 1), "upwards": (0, 0, 1), "higher": (0, 0, 1),
    "down": (0, 0, -1), "downward": (0, 0, -1), "downwards": (0, 0, -1),
    "lower": (0, 0, -1),
}
# Refused: the world frame (X forward, Y left, Z up) declares no north.
COMPASS_WORDS = {"north", "south", "east", "west", "northeast", "northwest", "southeast",
                 "southwest", "northward", "northwards", "southward", "southwards",
                 "eastward", "eastwards", "westward", "westwards", "northern", "southern",
                 "eastern", "western"}
# verb -> action; a command is relative when one of these appears
ACTION_VERBS: dict[str, str] = {
    "move": "move", "shift": "move", "translate": "move", "slide": "move", "nudge": "move",
    "displace": "move", "fly": "move", "go": "move", "head": "move", "drift": "move",
    "step": "move", "advance": "move", "retreat": "move", "strafe": "move",
    "climb": "climb", "ascend": "climb", "rise": "climb", "raise": "climb",
    "lift": "climb", "elevate": "climb",
    "descend": "descend", "drop": "descend", "lower": "descend", "sink": "descend",
    "rotate": "rotate", "turn": "rotate", "spin": "rotate", "yaw": "rotate",
    "revolve": "rotate", "twist": "rotate",
    "scale": "scale", "expand": "scale", "grow": "scale", "enlarge": "scale",
    "shrink": "scale", "contract": "scale", "stretch": "scale", "scoot": "move",
    "come": "move", "hop": "move", "swing": "rotate", "push": "move", "take": "move",
    "rot": "rotate", "send": "move", "sidestep": "move", "truck": "move", "hoist": "climb",
    "space": "scale",
    "spread": "scale", "tighten": "scale",
    "resize": "scale", "double": "scale", "halve": "scale", "triple": "scale",
    "widen": "scale", "compress": "scale", "inflate": "scale", "increase": "scale",
    "reduce": "scale", "decrease": "scale",
    "set": "move", "change": "move", "adjust": "move", "bring": "move",
    "swap": "swap", "exchange": "swap", "trade": "swap",
    "land": "land", "touchdown": "land", "park": "land", "takeoff": "takeoff", "launch": "takeoff",
    "return": "home", "mirror": "mirror", "flip": "mirror", "reflect": "mirror",
    "converge": "converge", "gather": "converge", "meet": "converge",
    "collapse": "converge", "cluster": "converge", "assemble": "converge",
    "regroup": "converge", "rendezvous": "converge", "huddle": "converge",
    "hold": "hold", "stop": "hold", "stay": "hold", "hover": "hold", "freeze": "hold",
    "halt": "hold", "pause": "hold", "remain": "hold", "keep": "hold",
}
# Multi-word cues that decide the action on their own.
ACTION_PHRASES: dict[str, str] = {
    "come together": "converge", "single point": "converge", "one point": "converge",
    "same point": "converge", "same spot": "converge", "same place": "converge",
    "bunch up": "converge",
    "directly opposite": "swap", "change places": "swap", "switch places": "swap",
    "swap places": "swap", "trade places": "swap", "switch positions": "swap",
    "switch spots": "swap", "switch sides": "swap", "change positions": "swap",
    "touch down": "land", "set down": "land", "come down and land": "land",
    "to the ground": "land", "on the ground": "land", "down to the ground": "land",
    "come back down": "land", "touch back down": "land", "get airborne": "takeoff",
    "go airborne": "takeoff", "get off the ground": "takeoff", "closer together": "scale",
    "swap sides": "swap",
    "opposite side": "swap", "to the opposite side": "mirror", "to the other side": "mirror",
    "point opposite": "mirror", "far side": "mirror",
    "through the middle": "mirror", "through the centre": "mirror",
    "through the center": "mirror", "pull in": "scale", "close in": "scale",
    "scoot over": "move",
    "take off": "takeoff", "lift off": "takeoff", "liftoff": "takeoff",
    "go home": "home", "come home": "home", "rth": "home", "rtb": "home", "rtl": "home",
    "fly home": "home", "head home": "home",
    "back home": "home", "return home": "home", "to the start": "home",
    "where you started": "home", "starting positions": "home", "start positions": "home",
    "starting position": "home", "start position": "home", "to base": "home",
    "launch positions": "home", "original positions": "home",
    "swap left and right": "mirror", "mirror image": "mirror",
    "left side to right side": "mirror",
    "back up": "move", "back off": "move", "back away": "move",
    "gather round": "converge", "gather around": "converge", "spread out": "scale",
    "twice as big": "scale", "twice as large": "scale", "twice the size": "scale",
    "bigger": "scale", "larger": "scale",
    "smaller": "scale", "wider": "scale", "tighter": "scale", "scale up": "scale",
    "narrower": "scale", "looser": "scale", "as wide": "scale",
    "scale down": "scale",
    "hold position": "hold", "in place": "hold", "where you are": "hold",
    "stand still": "hold", "stay put": "hold",
}
GROW_WORDS = ("expand", "grow", "enlarge", "spread", "spread out", "widen", "looser", "stretch",
              "bigger", "larger", "wider",
              "inflate", "scale up", "increase")
SHRINK_WORDS = ("shrink", "contract", "tighten", "smaller", "tighter", "compress", "narrower",
                "pull in", "close in", "closer together", "closer",
                "scale down", "reduce", "decrease")
MULTIPLIER_WORDS = {"double": 2.0, "twice": 2.0, "triple": 3.0, "thrice": 3.0,
                    "halve": 0.5}
CLOCKWISE = ("clockwise", "cw")
COUNTER_CLOCKWISE = ("counter clockwise", "counterclockwise", "anti clockwise",
                     "anticlockwise", "ccw", "widdershins")
FORM_VERBS = {"form", "make", "arrange", "create", "build", "assume", "shape", "draw",
              "organize", "organise", "position", "line", "place", "get", "take", "become",
              "formation", "pattern", "into"}
# Words that chain two commands; the planner takes one command at a time.
SEQUENCE_WORDS = ("then", "afterwards", "after that", "followed by", "and next", "finally")
REFERENCE_WORDS = {"the", "this", "that", "your", "our", "current", "existing", "same"}

EXAMPLES = (
    '"form a circle of radius 2 m at 2 m height"',
    '"form a 5x6 grid at a height of 2 meters"',
    '"form a sphere 3 m across"',
    '"move 2 m forward"',
    '"rotate 90 degrees clockwise"',
    '"all drones swap positions with the drone directly opposite"',
)
