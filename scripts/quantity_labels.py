"""Axis labels for the plot scripts, taken from the schemas (one source for names and
units): a scene parameter column ("contact.mu_p", or the pointer "/contact/mu_p") is looked
up in schemas/scene.schema.json, a statistic column ("mu_s_mean", "energy.dissipated.normal")
in schemas/summary.schema.json. The name is the node's "title"; the unit is the first
parenthesis of its "description" that reads as a unit ("(m/s)", "(kPa)"; "(dimensionless)"
gives none). A column with no title keeps its own name (with the unit), so a missing
title shows as such.
Symbols written mu_p, sigma_n, K_n in a title are set as mathtext ($\\mu_p$)."""
import functools
import json
import os
import re

SCHEMAS = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "schemas")

# Units as the schema descriptions write them: m/s, kPa, N m/rad, kg/m^3, 1/s, s.
_UNIT = re.compile(r"(?:^|\s)\(((?:[A-Za-z]{1,3}|1)(?:\^-?\d)?(?:[ /][A-Za-z]{1,3}(?:\^-?\d)?)*|dimensionless)\)")
_GREEK = {"mu", "sigma", "tau", "gamma", "beta", "delta", "phi", "nu"}
_SYMBOL = re.compile(r"\b([A-Za-z]+)_([A-Za-z0-9]+)\b")


@functools.lru_cache(maxsize=None)
def _schema(name):
    with open(os.path.join(SCHEMAS, name)) as f:
        return json.load(f)


def _path(schema, keys):
    """The schema nodes along a property path (as written, before a $ref is followed), or
    None when the schema has no such property."""
    def resolve(node):
        while "$ref" in node:
            target = schema
            for part in node["$ref"].lstrip("#/").split("/"):
                target = target[part]
            node = target
        return node

    nodes = [schema]
    for key in keys:
        node = resolve(nodes[-1]).get("properties", {}).get(key)
        if node is None:
            return None
        nodes.append(node)
    return nodes


def _unit(nodes):
    """The unit of the deepest node whose description names one: energy.dissipated.normal
    is in the J of energy.dissipated."""
    for node in reversed(nodes):
        m = _UNIT.search(node.get("description", ""))
        if m:
            return None if m.group(1) == "dimensionless" else m.group(1)
    return None


def _mathtext(text):
    def sub(m):
        head, tail = m.group(1), m.group(2)
        head = "\\" + head if head in _GREEK else head
        return f"${head}_{{{tail}}}$"
    return _SYMBOL.sub(sub, text)


def describe(column):
    """(name, unit) of a results column; unit None when dimensionless or unknown."""
    keys = column.lstrip("/").replace("/", ".").split(".")
    for schema in ("scene.schema.json", "summary.schema.json"):
        nodes = _path(_schema(schema), keys)
        if nodes is not None:
            title = nodes[-1].get("title")
            return (_mathtext(title) if title else column), _unit(nodes[1:])
    return column, None


def label(column, note=None):
    """'shear velocity (m/s)', 'interparticle friction $\\mu_{p}$'; note goes before the unit:
    label("mu_s_mean", "mean over the runs") -> 'slip friction $\\mu_{s}$, mean over the runs'."""
    name, unit = describe(column)
    if note:
        name += ", " + note
    return f"{name} ({unit})" if unit else name
