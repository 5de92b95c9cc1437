#!/usr/bin/env python3
"""Checks a CZML document against the packet and property shapes of the CZML schema.

There is no single official JSON Schema file for CZML to validate against offline; the
published definition is the CZML guide ("CZML Structure", "Packet" and the property pages of
the czml-writer wiki) and the JSON-schema-like files it is generated from
(AnalyticalGraphicsInc/czml-writer, Schema/*.json: Packet.json, Position.json,
InterpolatableProperty.json, Boolean.json, Double.json, Color.json, PositionList.json,
Polyline.json, PolylineMaterial.json, SolidColorMaterial.json, Path.json, Point.json, Label.json,
Ellipsoid.json, Orientation.json, Clock.json, ...). The tables below restate, for the packet
properties and graphics lnss writes and their common siblings, the property names and value
types of those files; every name not in them is refused, so a typo such as
"interpolationDegre" or a value of the wrong type fails here rather than being silently
ignored by Cesium.

Usage: check_czml.py FILE.czml  -> exit 0 (prints a summary) or 1 (one line per problem).
"""
import json
import re
import sys

ISO = re.compile(r"^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}(:\d{2}(\.\d+)?)?(Z|[+-]\d{2}:?\d{2})$")

# InterpolatableProperty.json: what every interpolatable property may add to its value keys.
INTERPOLATABLE = {
    "epoch": "date", "interpolationAlgorithm": ("LINEAR", "LAGRANGE", "HERMITE"),
    "interpolationDegree": "number", "forwardExtrapolationType": ("NONE", "HOLD", "EXTRAPOLATE"),
    "forwardExtrapolationDuration": "number", "backwardExtrapolationType": ("NONE", "HOLD", "EXTRAPOLATE"),
    "backwardExtrapolationDuration": "number",
}
# Every property value may be an {interval, ...} object, in an array of them, with "delete"
# and "reference" (Interval and ReferenceValue in the guide).
COMMON = {"interval": "interval", "delete": "boolean", "reference": "string"}

# Value properties: name -> (direct JSON types allowed, keys of the object form, interpolatable).
VALUES = {
    "Boolean": ({"boolean"}, {"boolean": "boolean"}, False),
    "Double": ({"number"}, {"number": "samples1"}, True),
    "Integer": ({"number"}, {"number": "samples1"}, True),
    "String": ({"string"}, {"string": "string"}, False),
    "Uri": ({"string"}, {"uri": "string"}, False),
    "Color": (set(), {"rgba": "rgba", "rgbaf": "rgbaf"}, True),
    "Position": (set(), {"referenceFrame": ("FIXED", "INERTIAL"), "cartesian": "samples3",
                         "cartographicRadians": "samples3", "cartographicDegrees": "samples3",
                         "cartesianVelocity": "samples6"}, True),
    "PositionList": (set(), {"referenceFrame": ("FIXED", "INERTIAL"), "cartesian": "list3",
                             "cartographicRadians": "list3", "cartographicDegrees": "list3",
                             "references": "references"}, False),
    "EllipsoidRadii": (set(), {"cartesian": "samples3"}, True),
    "PixelOffset": (set(), {"cartesian2": "samples2"}, True),
    "Orientation": (set(), {"unitQuaternion": "samples4", "velocityReference": "string"}, True),
    "ArcType": ({"string"}, {"arcType": ("NONE", "GEODESIC", "RHUMB")}, False),
    "HorizontalOrigin": ({"string"}, {"horizontalOrigin": ("LEFT", "CENTER", "RIGHT")}, False),
    "VerticalOrigin": ({"string"}, {"verticalOrigin": ("BASELINE", "BOTTOM", "CENTER", "TOP")}, False),
    "LabelStyle": ({"string"}, {"labelStyle": ("FILL", "OUTLINE", "FILL_AND_OUTLINE")}, False),
}
ENUMS = {"ArcType": ("NONE", "GEODESIC", "RHUMB"), "HorizontalOrigin": ("LEFT", "CENTER", "RIGHT"),
         "VerticalOrigin": ("BASELINE", "BOTTOM", "CENTER", "TOP"), "LabelStyle": ("FILL", "OUTLINE", "FILL_AND_OUTLINE")}

# Materials (Material.json / PolylineMaterial.json) and their sub-objects.
MATERIALS = {
    "solidColor": {"color": "Color"},
    "image": {"image": "Uri", "repeat": "PixelOffset", "color": "Color", "transparent": "Boolean"},
    "grid": {"color": "Color", "cellAlpha": "Double", "lineCount": "PixelOffset", "lineThickness": "PixelOffset",
             "lineOffset": "PixelOffset"},
    "polylineOutline": {"color": "Color", "outlineColor": "Color", "outlineWidth": "Double"},
    "polylineGlow": {"color": "Color", "glowPower": "Double", "taperPower": "Double"},
    "polylineArrow": {"color": "Color"},
    "polylineDash": {"color": "Color", "gapColor": "Color", "dashLength": "Double", "dashPattern": "Integer"},
}

# Graphics (Point.json, Label.json, Path.json, Polyline.json, Ellipsoid.json, Clock.json).
GRAPHICS = {
    "point": {"show": "Boolean", "pixelSize": "Double", "heightReference": "String", "color": "Color",
              "outlineColor": "Color", "outlineWidth": "Double", "scaleByDistance": "Double",
              "translucencyByDistance": "Double", "distanceDisplayCondition": "Double",
              "disableDepthTestDistance": "Double"},
    "label": {"show": "Boolean", "text": "String", "font": "String", "style": "LabelStyle", "scale": "Double",
              "showBackground": "Boolean", "backgroundColor": "Color", "pixelOffset": "PixelOffset",
              "horizontalOrigin": "HorizontalOrigin", "verticalOrigin": "VerticalOrigin", "fillColor": "Color",
              "outlineColor": "Color", "outlineWidth": "Double", "disableDepthTestDistance": "Double"},
    "path": {"show": "Boolean", "leadTime": "Double", "trailTime": "Double", "width": "Double",
             "resolution": "Double", "material": "Material", "distanceDisplayCondition": "Double"},
    "polyline": {"show": "Boolean", "positions": "PositionList", "arcType": "ArcType", "width": "Double",
                 "granularity": "Double", "material": "Material", "followSurface": "Boolean",
                 "shadows": "String", "depthFailMaterial": "Material", "clampToGround": "Boolean",
                 "zIndex": "Integer"},
    "ellipsoid": {"show": "Boolean", "radii": "EllipsoidRadii", "innerRadii": "EllipsoidRadii", "fill": "Boolean",
                  "material": "Material", "outline": "Boolean", "outlineColor": "Color", "outlineWidth": "Double",
                  "stackPartitions": "Integer", "slicePartitions": "Integer", "subdivisions": "Integer",
                  "shadows": "String", "heightReference": "String"},
}
CLOCK = {"interval": "interval", "currentTime": "date", "multiplier": "number",
         "range": ("UNBOUNDED", "CLAMPED", "LOOP_STOP"), "step": ("TICK_DEPENDENT", "SYSTEM_CLOCK_MULTIPLIER", "SYSTEM_CLOCK")}
PACKET = {"id": "string", "delete": "boolean", "name": "string", "parent": "string", "description": "String",
          "clock": "clock", "version": "string", "availability": "availability", "properties": "object",
          "position": "Position", "orientation": "Orientation", "viewFrom": "object",
          "billboard": "object", "box": "object", "corridor": "object", "cylinder": "object", "ellipse": "object",
          "model": "object", "polygon": "object", "rectangle": "object", "wall": "object",
          **{g: g for g in GRAPHICS}, "ellipsoid": "ellipsoid"}


class Checker:
    def __init__(self):
        self.problems = []

    def bad(self, where, what):
        self.problems.append(f"{where}: {what}")

    def date(self, where, v):
        if not isinstance(v, str) or not ISO.match(v):
            self.bad(where, f"expected an ISO 8601 date-time, got {v!r}")

    def interval(self, where, v):
        parts = v.split("/") if isinstance(v, str) else []
        if len(parts) != 2:
            self.bad(where, f"expected an ISO 8601 interval start/stop, got {v!r}")
            return
        for p in parts:
            self.date(where, p)

    def samples(self, where, v, n, list_only=False):
        if not isinstance(v, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            self.bad(where, "expected an array of numbers")
            return
        if list_only:
            if len(v) % n:
                self.bad(where, f"expected a multiple of {n} numbers, got {len(v)}")
            return
        if len(v) != n and len(v) % (n + 1):
            self.bad(where, f"expected {n} numbers or [t, {n} values] samples, got {len(v)} numbers")
        elif len(v) != n:
            times = v[0::n + 1]
            if any(b <= a for a, b in zip(times, times[1:])):
                self.bad(where, "sample times must increase")

    def leaf(self, where, kind, v):
        if isinstance(kind, tuple):
            if v not in kind:
                self.bad(where, f"expected one of {', '.join(kind)}, got {v!r}")
        elif kind == "boolean":
            if not isinstance(v, bool):
                self.bad(where, "expected a boolean")
        elif kind == "string":
            if not isinstance(v, str):
                self.bad(where, "expected a string")
        elif kind == "number":
            if not isinstance(v, (int, float)) or isinstance(v, bool):
                self.bad(where, "expected a number")
        elif kind == "date":
            self.date(where, v)
        elif kind == "interval":
            self.interval(where, v)
        elif kind in ("rgba", "rgbaf"):
            self.samples(where, v, 4)
            if kind == "rgba" and isinstance(v, list) and not all(isinstance(x, int) and 0 <= x <= 255
                                                                  for i, x in enumerate(v) if len(v) == 4 or i % 5):
                self.bad(where, "rgba components must be integers 0-255")
        elif kind == "samples1" and isinstance(v, (int, float)) and not isinstance(v, bool):
            pass  # a constant number
        elif kind.startswith("samples"):
            self.samples(where, v, int(kind[-1]))
        elif kind.startswith("list"):
            self.samples(where, v, int(kind[-1]), list_only=True)
        elif kind == "references":
            if not isinstance(v, list) or not all(isinstance(r, str) and "#" in r for r in v):
                self.bad(where, "expected an array of 'id#property' references")
        else:
            raise AssertionError(kind)

    def value(self, where, type_name, v, refs):
        """A value property (Boolean, Double, Color, Position...): direct, object or interval array."""
        if isinstance(v, list) and (type_name not in ("Double", "Integer") or any(isinstance(x, dict) for x in v)):
            for i, item in enumerate(v):
                if not isinstance(item, dict):
                    self.bad(f"{where}[{i}]", "expected an interval object")
                else:
                    self.value(f"{where}[{i}]", type_name, item, refs)
            return
        direct, keys, interpolatable = VALUES[type_name]
        jtype = {bool: "boolean", str: "string", int: "number", float: "number"}.get(type(v))
        if jtype in direct:
            if type_name in ENUMS and v not in ENUMS[type_name]:
                self.bad(where, f"expected one of {', '.join(ENUMS[type_name])}, got {v!r}")
            return
        if not isinstance(v, dict):
            self.bad(where, f"expected a {type_name} value")
            return
        allowed = dict(COMMON, **keys, **(INTERPOLATABLE if interpolatable else {}))
        for k, x in v.items():
            if k not in allowed:
                self.bad(f"{where}.{k}", f"not a property of {type_name} (CZML schema)")
            elif k == "reference":
                refs.append((f"{where}.{k}", x))
                self.leaf(f"{where}.{k}", "string", x)
            elif k == "references":
                self.leaf(f"{where}.{k}", "references", x)
                refs.extend((f"{where}.{k}", r) for r in x if isinstance(r, str))
            else:
                self.leaf(f"{where}.{k}", allowed[k], x)

    def material(self, where, v, refs):
        items = v if isinstance(v, list) else [v]
        for item in items:
            if not isinstance(item, dict):
                self.bad(where, "expected a material object")
                continue
            for k, x in item.items():
                if k == "interval":
                    self.interval(f"{where}.interval", x)
                elif k in MATERIALS:
                    if not isinstance(x, dict):
                        self.bad(f"{where}.{k}", "expected an object")
                        continue
                    for p, y in x.items():
                        if p not in MATERIALS[k]:
                            self.bad(f"{where}.{k}.{p}", f"not a property of the {k} material")
                        else:
                            self.value(f"{where}.{k}.{p}", MATERIALS[k][p], y, refs)
                else:
                    self.bad(f"{where}.{k}", "not a material (CZML schema)")

    def graphics(self, where, name, v, refs):
        if not isinstance(v, dict):
            self.bad(where, "expected an object")
            return
        for k, x in v.items():
            if k == "interval":
                self.interval(f"{where}.interval", x)
                continue
            t = GRAPHICS[name].get(k)
            if t is None:
                self.bad(f"{where}.{k}", f"not a property of {name} (CZML schema)")
            elif t == "Material":
                self.material(f"{where}.{k}", x, refs)
            elif t in VALUES:
                self.value(f"{where}.{k}", t, x, refs)
            else:
                self.leaf(f"{where}.{k}", "string", x)

    def packet(self, i, p, refs):
        where = f"packet {i} ({p.get('id', '?')})" if isinstance(p, dict) else f"packet {i}"
        if not isinstance(p, dict):
            self.bad(where, "expected an object")
            return
        for k, v in p.items():
            t = PACKET.get(k)
            if t is None:
                self.bad(f"{where}.{k}", "not a packet property (CZML schema, Packet.json)")
            elif t == "clock":
                if i != 0:
                    self.bad(f"{where}.clock", "only valid on the document packet")
                for c, x in (v.items() if isinstance(v, dict) else []):
                    if c not in CLOCK:
                        self.bad(f"{where}.clock.{c}", "not a clock property (Clock.json)")
                    else:
                        self.leaf(f"{where}.clock.{c}", CLOCK[c], x)
            elif t == "availability":
                for a in (v if isinstance(v, list) else [v]):
                    self.interval(f"{where}.availability", a)
            elif t in GRAPHICS:
                self.graphics(f"{where}.{k}", t, v, refs)
            elif t in VALUES:
                self.value(f"{where}.{k}", t, v, refs)
            elif t == "object":
                if not isinstance(v, dict):
                    self.bad(f"{where}.{k}", "expected an object")
            else:
                self.leaf(f"{where}.{k}", t, v)

    def document(self, doc):
        if not isinstance(doc, list) or not doc:
            self.bad("document", "a CZML document is a non-empty JSON array of packets")
            return
        first = doc[0]
        if not isinstance(first, dict) or first.get("id") != "document":
            self.bad("packet 0", "the first packet must be the document packet (id \"document\")")
        elif first.get("version") != "1.0":
            self.bad("packet 0", "the document packet must state version \"1.0\"")
        refs, ids = [], set()
        for i, p in enumerate(doc):
            self.packet(i, p, refs)
            if isinstance(p, dict) and "id" in p:
                if p["id"] in ids:
                    self.bad(f"packet {i}", f"duplicate id {p['id']!r}")
                ids.add(p["id"])
        by_id = {p["id"]: p for p in doc if isinstance(p, dict) and "id" in p}
        for where, r in refs:  # "id#property" must name an existing packet with that property
            target, _, prop = r.partition("#")
            if target not in by_id or prop.split(".")[0] not in by_id[target]:
                self.bad(where, f"reference {r!r} names no such packet property")
        return ids


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        doc = json.load(f)
    c = Checker()
    ids = c.document(doc)
    for p in c.problems[:50]:
        print(f"{argv[1]}: {p}")
    if len(c.problems) > 50:
        print(f"{argv[1]}: ... {len(c.problems) - 50} more problems")
    if c.problems:
        return 1
    print(f"{argv[1]}: {len(doc)} packets, {len(ids or ())} ids: CZML shape OK")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
