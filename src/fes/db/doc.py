"""An HTML reference of the FESDB format, generated from the schema's annotations and the catalogue.

The schema (``schema/fesdb.xsd``) documents every element and attribute; the catalogue documents every
record type. :func:`write_reference` turns both, with the unit vocabulary, into one self-contained page,
so the reference cannot drift from what the loader checks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import jinja2
from lxml import etree

from .model import Database
from .schema import schema_path
from .units import DIMENSIONS, SI_UNIT, UNITS, units_of
from .values import format_array

XS = "{http://www.w3.org/2001/XMLSchema}"


@dataclass
class AttributeDoc:
    name: str
    type: str
    use: str
    default: str
    doc: str


@dataclass
class ElementDoc:
    name: str
    context: str
    doc: str
    attributes: list[AttributeDoc] = field(default_factory=list)
    children: list[str] = field(default_factory=list)
    content: str = ""
    constraints: list[str] = field(default_factory=list)


def _doc(node) -> str:
    if node is None:
        return ""
    d = node.find(f"{XS}annotation/{XS}documentation")
    return " ".join((d.text or "").split()) if d is not None else ""


def _strip(name: str | None) -> str:
    return (name or "").split(":")[-1]


@dataclass
class SchemaDoc:
    """What the schema documents: itself, its elements, and its named value types."""

    doc: str
    elements: list[ElementDoc]
    value_types: dict[str, str]
    enumerations: dict[str, list[tuple[str, str]]]


def schema_elements(path: Path | None = None) -> SchemaDoc:
    """Every element declaration of the schema with its documentation, attributes and children, and the
    documentation of its named value types (with their enumerations)."""
    root = etree.parse(str(path or schema_path()), etree.XMLParser(resolve_entities=False, no_network=True)).getroot()
    complex_types = {c.get("name"): c for c in root.iter(f"{XS}complexType") if c.get("name")}
    simple_docs = {s.get("name"): _doc(s) for s in root.iter(f"{XS}simpleType") if s.get("name")}
    simple_docs.update({name: _doc(c) for name, c in complex_types.items()})
    enumerations = {
        s.get("name"): [(e.get("value"), _doc(e)) for e in s.iter(f"{XS}enumeration")]
        for s in root.iter(f"{XS}simpleType") if s.get("name")
    }

    def collect(ct, e: ElementDoc) -> None:
        if ct is None:
            return
        for node in ct.iter():
            if node.tag == f"{XS}extension" and node.get("base"):
                base = complex_types.get(_strip(node.get("base")))
                if base is not None and base is not ct:
                    collect(base, e)
                elif e.content == "":
                    e.content = _strip(node.get("base"))
        for a in ct.iter(f"{XS}attribute"):
            st = a.find(f"{XS}simpleType")
            typ = _strip(a.get("type")) or (
                "pattern " + st.find(f".//{XS}pattern").get("value") if st is not None and st.find(f".//{XS}pattern") is not None
                else "string")
            e.attributes.append(AttributeDoc(a.get("name"), typ, a.get("use", "optional"), a.get("default", ""), _doc(a)))
        for c in ct.iter(f"{XS}element"):
            name = c.get("name") or _strip(c.get("ref"))
            if name not in e.children:
                e.children.append(name)

    out: list[ElementDoc] = []
    for el in root.iter(f"{XS}element"):
        if not el.get("name"):
            continue
        parent = el.getparent()
        owner = None
        while parent is not None:
            if parent.tag == f"{XS}element" and parent.get("name"):
                owner = parent.get("name")
                break
            if parent.tag == f"{XS}complexType" and parent.get("name"):
                owner = parent.get("name")
                break
            parent = parent.getparent()
        e = ElementDoc(el.get("name"), owner or "(root or global)", _doc(el))
        ct = el.find(f"{XS}complexType")
        if ct is None and el.get("type"):
            ct = complex_types.get(_strip(el.get("type")))
            if ct is None:
                e.content = _strip(el.get("type"))
        if ct is not None and e.content == "" and ct.find(f"{XS}simpleContent") is not None:
            e.content = "text"
        collect(ct, e)
        for c in el:
            if c.tag in (f"{XS}key", f"{XS}unique", f"{XS}keyref"):
                e.constraints.append(_doc(c))
        if not e.doc and ct is not None:
            e.doc = _doc(ct)
        out.append(e)
    return SchemaDoc(_doc(root), out, simple_docs, {k: v for k, v in enumerations.items() if v})


_TEMPLATE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>FESDB reference</title>
<style>
body { font-family: sans-serif; max-width: 72em; margin: 2em auto; line-height: 1.4; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; width: 100%; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } code { background: #f5f5f5; padding: 0 0.2em; }
h2 { border-bottom: 2px solid #446; margin-top: 2em; } h3 { margin-bottom: 0.2em; }
.muted { color: #666; }
</style></head><body>
<h1>FESDB reference</h1>
<p>{{ schema_doc }}</p>
<p class="muted">Generated from <code>{{ schema }}</code> (namespace <code>urn:fes:fesdb:1</code>) and the
catalogue of {{ n_files }} file(s). Every element and attribute below is documented in the schema itself; every
record type in the catalogue.</p>
<ul><li><a href="#elements">Elements</a></li><li><a href="#values">Value types</a></li><li><a href="#units">Units</a></li>
<li><a href="#types">Record types</a> ({{ types|length }})</li></ul>

<h2 id="elements">Elements</h2>
{% for e in elements %}
<h3 id="el-{{ e.context }}-{{ e.name }}"><code>&lt;{{ e.name }}&gt;</code>
  <span class="muted">in {{ e.context }}</span></h3>
<p>{{ e.doc }}</p>
{% if e.content %}<p class="muted">Content: {{ e.content }}{% if simple_docs.get(e.content) %}: {{ simple_docs[e.content] }}{% endif %}</p>{% endif %}
{% if e.children %}<p class="muted">Children: {% for c in e.children %}<code>{{ c }}</code>{% if not loop.last %}, {% endif %}{% endfor %}</p>{% endif %}
{% for c in e.constraints %}<p class="muted">Constraint: {{ c }}</p>{% endfor %}
{% if e.attributes %}
<table><tr><th>attribute</th><th>type</th><th>use</th><th>default</th><th>meaning</th></tr>
{% for a in e.attributes %}<tr><td><code>{{ a.name }}</code></td><td>{{ a.type }}</td><td>{{ a.use }}</td>
<td>{{ a.default }}</td><td>{{ a.doc }}</td></tr>
{% endfor %}</table>{% endif %}
{% endfor %}

<h2 id="values">Value types</h2>
<table><tr><th>type</th><th>meaning</th><th>values</th></tr>
{% for name, doc in simple_docs.items() %}<tr><td><code>{{ name }}</code></td><td>{{ doc }}</td>
<td>{% for v, d in enumerations.get(name, []) %}<code>{{ v }}</code>: {{ d }}{% if not loop.last %}<br>{% endif %}{% endfor %}</td></tr>
{% endfor %}</table>

<h2 id="units">Units</h2>
<p>A closed vocabulary; values are converted to SI at load time (<code>si = value * scale + offset</code>).</p>
<table><tr><th>dimension</th><th>SI unit</th><th>units (scale to SI)</th></tr>
{% for d in dimensions %}<tr><td>{{ d.name }}</td><td><code>{{ d.si }}</code></td>
<td>{% for u in d.units %}<code>{{ u.symbol }}</code> ({{ "%.10g"|format(u.scale) }}{% if u.offset %}, +{{ u.offset }}{% endif %}){% if not loop.last %}, {% endif %}{% endfor %}</td></tr>
{% endfor %}</table>

<h2 id="types">Record types</h2>
{% for t in types %}
<h3 id="type-{{ t.name }}"><code>{{ t.name }}</code> <span class="muted">{{ t.location }}</span></h3>
<p>{{ t.description }}</p>
{% if t.parameters %}
<table><tr><th>parameter</th><th>kind / dimension (SI)</th><th>shape</th><th>default (SI)</th><th>bounds (SI)</th><th>meaning</th></tr>
{% for p in t.parameters %}<tr><td><code>{{ p.name }}</code></td><td>{{ p.kind }}</td><td>{{ p.shape }}</td>
<td>{{ p.default }}</td><td>{{ p.bounds }}</td><td>{{ p.description }}</td></tr>
{% endfor %}</table>{% endif %}
{% if t.ports %}
<table><tr><th>port</th><th>direction</th><th>shape</th><th>unit</th><th>feedthrough</th><th>meaning</th></tr>
{% for p in t.ports %}<tr><td><code>{{ p.name }}</code></td><td>{{ p.direction }}</td><td>{{ p.shape }}</td>
<td>{{ p.unit }}</td><td>{{ p.feedthrough }}</td><td>{{ p.description }}</td></tr>
{% endfor %}</table>{% endif %}
{% if t.roles %}<p>Roles: {% for r in t.roles %}<code>{{ r }}</code>{% if not loop.last %}, {% endif %}{% endfor %}</p>{% endif %}
<p class="muted">{{ t.n_records }} record(s) of this type in the database.</p>
{% endfor %}
</body></html>
"""


def _shape(s) -> str:
    return " x ".join(str(x) for x in s) if s else "scalar"


def write_reference(db: Database, out_dir: Path) -> Path:
    """Write ``out_dir/index.html``: the schema's elements, the units and the record types of ``db``."""
    sd = schema_elements()
    types = []
    for name in sorted(db.types):
        t = db.types[name]
        params = []
        for p in t.parameters.values():
            if p.kind == "real":
                kind = f"{p.dimension.replace('_', ' ')} ({SI_UNIT[p.dimension]})" + (", integer" if p.integer else "")
                default = "required" if p.default is None else format_array(p.default)
                bounds = f"[{'-inf' if p.lower is None else p.lower:}, {'inf' if p.upper is None else p.upper}]"
            else:
                kind = p.kind + (f": {' | '.join(p.choices)}" if p.choices else "")
                default = "required" if p.default is None else repr(p.default)
                bounds = ""
            params.append(dict(name=p.name, kind=kind, shape=_shape(p.shape) if p.kind == "real" else "",
                               default=default, bounds=bounds, description=p.description))
        ports = [dict(name=p.name, direction="input", shape=_shape(p.shape), unit=p.unit, feedthrough="",
                      description=p.description) for p in t.inputs.values()]
        ports += [dict(name=p.name, direction="output", shape=_shape(p.shape), unit=p.unit,
                       feedthrough=" ".join(p.feedthrough) or "none", description=p.description)
                  for p in t.outputs.values()]
        roles = [r.name + (f" ({_role_terms(r)})" if _role_terms(r) else "") for r in t.role_specs.values()]
        types.append(dict(name=name, description=t.description, parameters=params, ports=ports, roles=roles,
                          location=str(t.location), n_records=sum(1 for r in db.records.values() if r.type == name)))
    dims = [dict(name=d, si=SI_UNIT[d], units=[UNITS[s] for s in units_of(d)]) for d in DIMENSIONS]
    env = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined)
    html = env.from_string(_TEMPLATE).render(
        schema=str(schema_path()), schema_doc=sd.doc, n_files=len(db.files), elements=sd.elements,
        simple_docs=sd.value_types, enumerations=sd.enumerations,
        dimensions=dims, types=types,
    )
    out_dir.mkdir(parents=True, exist_ok=True)
    target = out_dir / "index.html"
    target.write_text(html, encoding="utf-8")
    return target


def _role_terms(role) -> str:
    """What a role takes, for the reference: ``scenario; at most 1; no cycle``."""
    terms = [" or ".join(role.types)] if role.types else []
    if role.most is not None:
        terms.append(f"at most {role.most}")
    if role.acyclic:
        terms.append("no cycle")
    return "; ".join(terms)
