#!/usr/bin/python3
"""vehicle_toml: a vehicle file as tandem reads it, for Python that reads one
itself (tests/integration/scenario_test.py).

A vehicle file may name a robot-type file (`robot_type = "..."`, relative to
it) that it is read on top of: the type's tables first, the vehicle's keys
override key by key inside tables, arrays and other values are replaced whole
(docs/vehicle-file.md "Robot types"; the C++ loader is vehicle/robot_type.cpp).
tandem itself checks the files and reports every problem with its file and
line; this module only merges, and raises ValueError for what would leave
nothing to merge.

  load(path)         the merged vehicle as a dict, robot.urdf an absolute path
  dumps(vehicle)     TOML text of such a dict: a vehicle file written out in full
  write(path, d)     dumps() into a file, e.g. a changed copy for a test

  scripts/vehicle_toml.py FILE   prints FILE written out in full
"""
import json
import os
import re
import sys
import tomllib

# Keys a robot-type file may not hold: a name is per vehicle, types do not chain.
NOT_IN_TYPE = ("name", "robot_type")


def _merge_under(doc, base):
    for key, value in base.items():
        if key not in doc:
            doc[key] = value
        elif isinstance(doc[key], dict) and isinstance(value, dict):
            _merge_under(doc[key], value)


def load(path):
    """The vehicle file at `path`, merged on its robot type. robot.urdf is
    resolved from the folder of the file that set it, as tandem does, and
    made absolute, so that the dict can be written anywhere."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    urdf_from = path
    relative = doc.pop("robot_type", "")
    if relative:
        type_path = os.path.normpath(os.path.join(os.path.dirname(path), relative))
        try:
            with open(type_path, "rb") as f:
                base = tomllib.load(f)
        except (OSError, tomllib.TOMLDecodeError) as e:
            raise ValueError(f"{path}: robot_type: robot-type file {type_path}: {e}") from e
        for key in NOT_IN_TYPE:
            if key in base:
                raise ValueError(f"{type_path}: {key}: not allowed in a robot-type file")
        if "urdf" not in doc.get("robot", {}):
            urdf_from = type_path
        # A node of another type replaces the type's node whole, as
        # vehicle/robot_type.cpp does (a refitted drive keeps none of its keys).
        for name, node in doc.get("nodes", {}).items():
            theirs = base.get("nodes", {}).get(name)
            # A node without `type` is a CiA 402 arm drive (vehicle_can.cpp's default).
            if isinstance(node, dict) and isinstance(theirs, dict) and "type" in node \
                    and node["type"] != theirs.get("type", "cia402_cst"):
                del base["nodes"][name]
        _merge_under(doc, base)
    robot = doc.get("robot", {})
    if isinstance(robot.get("urdf"), str):
        robot["urdf"] = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(urdf_from)), robot["urdf"]))
    return doc


def _key(k):
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else json.dumps(k)


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string: the same escapes, \uXXXX included
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise ValueError(f"vehicle_toml: cannot write a {type(v).__name__}: {v!r}")


def dumps(vehicle, _path=()):
    """TOML text of `vehicle`: keys first, then each table under its header."""
    out = "".join(f"{_key(k)} = {_value(v)}\n" for k, v in vehicle.items() if not isinstance(v, dict))
    for k, v in vehicle.items():
        if isinstance(v, dict):
            path = _path + (k,)
            out += "\n[" + ".".join(_key(p) for p in path) + "]\n" + dumps(v, path)
    return out


def write(path, vehicle):
    with open(path, "w") as f:
        f.write(dumps(vehicle))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: vehicle_toml.py VEHICLE_FILE")
    try:
        sys.stdout.write(dumps(load(sys.argv[1])))
    except (OSError, ValueError, tomllib.TOMLDecodeError) as e:
        sys.exit(f"vehicle_toml: {e}")
