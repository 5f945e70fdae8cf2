"""Write the bad-input corpus of the database tests (tests/data/db/bad/).

Each case is a self-contained FESDB file with a small catalogue; the line of each expected problem is
marked with '@@' in the case's body, and written with the expected message fragment in an
'<!-- expect LINE: FRAGMENT -->' comment at the top, which tests/test_db_corpus.py checks against the
loader (every expected problem found, no other problem reported). Run from the repository root:

    python tests/data/db/make_corpus.py
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent / "bad"

CATALOGUE = """  <catalogue>
    <type name="t.servo">
      <parameter name="time_constant" dimension="time" min="0.001" max="10"/>
      <parameter name="rate_limit" dimension="angular_rate" default="1"/>
      <parameter name="gain" default="1"/>
      <parameter name="grade" kind="text" choices="transport subscale" default="transport"/>
      <parameter name="mass" dimension="mass" default="1000" min="1"/>
      <parameter name="xcg" default="0.25"/>
      <parameter name="k" default="1"/>
      <parameter name="j" default="1"/>
      <parameter name="M" shape="3 3" default="0"/>
      <input name="command" unit="rad"/>
      <input name="distance" unit="m"/>
      <output name="position" unit="rad" feedthrough=""/>
      <output name="rate" unit="rad/s"/>
      <role name="source"/>
    </type>
    <type name="t.matrix">
      <parameter name="A" shape="n n"/>
      <parameter name="B" shape="n m"/>
    </type>
  </catalogue>
"""

HEAD = '<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="corpus-1">\n'

# name -> (fragments in order of the @@ markers, body of <table name="t">, or a whole document with
# {catalogue} and a "@@" per expected problem)
S = '<record id="s1" type="t.servo">'
CASES: dict[str, tuple[list[str], str]] = {
    "unit_dimension": (["unit 'deg' measures angle"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="deg"/>@@
    </record>"""),
    "unknown_type": (["unknown record type 't.servoo'; did you mean 't.servo'?"], """
    <record id="s1" type="t.servoo">@@
    </record>"""),
    "missing_required": (["lacks the required parameter 'time_constant'"], f"""
    {S}@@
      <parameter name="gain" value="2"/>
    </record>"""),
    "unknown_parameter": (["has no parameter 'tau'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="tau" value="0.15" unit="s"/>@@
    </record>"""),
    "text_not_in_choices": (["'military' is not one of the choices: transport, subscale"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="grade" value="military"/>@@
    </record>"""),
    "uniform_low_not_below_high": (["low (0.2 s) must be less than high (0.1 s)"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="s">
        <uncertainty distribution="uniform" low="0.2" high="0.1"/>@@
      </parameter>
    </record>"""),
    "sigma_not_positive": (["sigma must be > 0"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" value="1">
        <uncertainty distribution="normal" sigma="0"/>@@
      </parameter>
    </record>"""),
    "nominal_outside_support": (["the nominal value 0.15 s is outside the support [0.2 s, 0.3 s]"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="s">
        <uncertainty distribution="uniform" low="0.2" high="0.3"/>@@
      </parameter>
    </record>"""),
    "choice_nominal_not_a_value": (["the nominal value 3 is not one of the choice's values"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" value="3">
        <uncertainty distribution="choice" values="1 2"/>@@
      </parameter>
    </record>"""),
    "choice_weights_count": (["2 weights for 3 values"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" value="2">
        <uncertainty distribution="choice" values="1 2 3" weights="1 1"/>@@
      </parameter>
    </record>"""),
    "lognormal_nominal_not_positive": (["outside the lognormal support"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" value="-1">
        <uncertainty distribution="lognormal" sigma="0.2" median="1"/>@@
      </parameter>
    </record>"""),
    "uncertainty_argument_not_applicable": (["argument 'sigma' does not apply to a uniform distribution"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="s">
        <uncertainty distribution="uniform" low="0.1" high="0.2" sigma="0.01"/>@@
      </parameter>
    </record>"""),
    "uncertainty_argument_missing": (["a truncnormal distribution needs 'low'"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="s">
        <uncertainty distribution="truncnormal" sigma="0.01" high="0.2"/>@@
      </parameter>
    </record>"""),
    "value_outside_bounds": (["the value (20 s) is outside the bounds [0.001 s, 10 s]"], f"""
    {S}
      <parameter name="time_constant" value="20" unit="s"/>@@
    </record>"""),
    "record_bounds": (["the value (3) is outside the bounds [0, 2]"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" value="3" min="0" max="2"/>@@
    </record>"""),
    "support_outside_bounds": (["the uniform support [0.1 s, 12 s] goes outside the parameter's bounds"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="s">
        <uncertainty distribution="uniform" low="0.1" high="12"/>@@
      </parameter>
    </record>"""),
    "normal_on_bounded_parameter": (["use truncnormal for a bounded parameter"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="s">
        <uncertainty distribution="normal" sigma="0.01"/>@@
      </parameter>
    </record>"""),
    "matrix_wrong_shape": (["wrong shape: expected a 3x3 matrix, got a 2x3 matrix"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="M" value="1 0 0; 0 1 0"/>@@
    </record>"""),
    "named_sizes_disagree": (["size 'n' is 2 elsewhere in the record but 3 here"], """
    <record id="m1" type="t.matrix">
      <parameter name="A" value="1 0; 0 1"/>
      <parameter name="B" value="1; 2; 3"/>@@
    </record>"""),
    "ragged_matrix": (["matrix row 2 has 1 numbers, row 1 has 2"], """
    <record id="m1" type="t.matrix">
      <parameter name="A" value="1 0; 1"/>@@
      <parameter name="B" value="1; 2"/>
    </record>"""),
    "value_not_a_number": (["'abc' is not a number"], f"""
    {S}
      <parameter name="time_constant" value="abc" unit="s"/>@@
    </record>"""),
    "value_and_expr": (["give exactly one of 'value' and 'expr'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" expr="0.1" unit="s"/>@@
    </record>"""),
    "expression_syntax": (["syntax error"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="mass *"/>@@
    </record>"""),
    "expression_unknown_name": (["reads 'mas', which is not a parameter of 's1'; did you mean 'mass'?"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="mas * 2"/>@@
    </record>"""),
    "expression_does_not_evaluate": (["does not evaluate: invalid value encountered in sqrt"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="sqrt(-xcg)"/>@@
    </record>"""),
    "expression_shapes": (["per-run shapes 2 and 2x2 do not match"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="[1, 2] * [[1, 2], [3, 4]]"/>@@
    </record>"""),
    "expression_wrong_shape": (["has the wrong shape: expected a 3x3 matrix, got a vector of 3"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="M" expr="[1, 2, xcg]"/>@@
    </record>"""),
    "expression_wrong_dimension": (["expression 'time_constant' is time, but 'rate_limit' of t.servo is angular rate"],
                                   f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="rate_limit" expr="time_constant" unit="rad/s"/>@@
    </record>"""),
    "expression_adds_dimensions": (["s1.gain: expression 'time_constant + mass' joins time and mass in '+'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="time_constant + mass"/>@@
    </record>"""),
    "expression_unsafe": (["only these functions may be called"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="__import__('os').getcwd()"/>@@
    </record>"""),
    "expression_unknown_function": (["unknown function '__import__'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="__import__('os')"/>@@
    </record>"""),
    "expression_unit_not_si": (["an expression is evaluated in SI, so its unit must be 's', not 'ms'"], f"""
    {S}
      <parameter name="time_constant" expr="0.1" unit="ms"/>@@
    </record>"""),
    "derived_cannot_be_uncertain": (["is derived by an expression and cannot be uncertain"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="2 * xcg">
        <uncertainty distribution="uniform" low="0" high="1"/>@@
      </parameter>
    </record>"""),
    "cycle_of_derived_parameters": (["cycle of derived parameters: s1.k -> s1.j -> s1.k"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="k" expr="j * 2"/>@@
      <parameter name="j" expr="k + 1"/>
    </record>"""),
    "dangling_link": (["there is no record 'nobody'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link role="source" to="nobody"/>@@
    </record>"""),
    "ambiguous_link": (["ambiguous, 's2' (t.servo) has outputs position, rate; write s2.PORT"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link port="command" to="s2"/>@@
    </record>
    <record id="s2" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "undeclared_input_port": (["type t.servo has no input port 'cmd'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link port="cmd" to="s2.position"/>@@
    </record>
    <record id="s2" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "undeclared_output_port": (["'s2' (t.servo) has no output port 'pos'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link port="command" to="s2.pos"/>@@
    </record>
    <record id="s2" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "port_units_disagree": (["output 'position' is in 'rad', input 'distance' in 'm'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link port="distance" to="s2.position"/>@@
    </record>
    <record id="s2" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "parameter_link_dimension": (["s2.time_constant is time, but 'mass' of t.servo is mass"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link parameter="mass" to="s2.time_constant"/>@@
    </record>
    <record id="s2" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "parameter_given_and_linked": (["parameter 'gain' is given a value and also linked"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" value="2"/>@@
      <link parameter="gain" to="s2.gain"/>
    </record>
    <record id="s2" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "undeclared_role": (["type t.servo has no role 'target'; its roles: source"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link role="target" to="s1"/>@@
    </record>"""),
    "link_two_kinds": (["a link names exactly one of port, parameter and role (port and role given)"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <link port="command" role="source" to="s1"/>@@
    </record>"""),
    "polygon_nominal_outside": (["the nominal point (mass=160 t, xcg=0.25) is outside the polygon"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="mass" value="160" unit="t"/>
      <parameter name="xcg" value="0.25"/>
      <joint name="envelope" kind="polygon" parameters="mass xcg" units="t 1">@@
        <row>100 0.15</row> <row>150 0.20</row> <row>150 0.31</row> <row>100 0.31</row>
      </joint>
    </record>"""),
    "polygon_edges_cross": (["the polygon's edges 1-2 and 3-4 cross"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="mass" value="120" unit="t"/>
      <parameter name="xcg" value="0.25"/>
      <joint name="envelope" kind="polygon" parameters="mass xcg" units="t 1">@@
        <row>100 0.15</row> <row>150 0.31</row> <row>150 0.15</row> <row>100 0.31</row>
      </joint>
    </record>"""),
    "joint_correlation_not_positive_definite": (["the correlation matrix is not positive definite"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="k" value="0"/>
      <parameter name="j" value="0"/>
      <parameter name="gain" value="0"/>
      <joint name="noise" kind="normal" parameters="k j gain" units="1 1 1">
        <sigma>1 1 1</sigma>
        <correlation>1 0.9 -0.9; 0.9 1 0.9; -0.9 0.9 1</correlation>@@
      </joint>
    </record>"""),
    "joint_table_nominal_not_a_case": (["the nominal values are not one of the table's cases"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="mass" value="130" unit="t"/>
      <parameter name="xcg" value="0.25"/>
      <joint name="cases" kind="table" parameters="mass xcg" units="t 1">@@
        <row>120 0.23</row>
        <row weight="2">140 0.28</row>
      </joint>
    </record>"""),
    "joint_row_overflows": (["a row is not a list of finite numbers: '1e309' is too large"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="mass" value="130" unit="t"/>
      <parameter name="xcg" value="0.25"/>
      <joint name="cases" kind="table" parameters="mass xcg" units="t 1">
        <row>130 0.25</row>
        <row>1e309 0.28</row>@@
      </joint>
    </record>"""),
    "uncertainty_argument_overflows": (["high is not finite: '1e309' is too large"], f"""
    {S}
      <parameter name="time_constant" value="0.15" unit="s">
        <uncertainty distribution="uniform" low="0.1" high="1e309"/>@@
      </parameter>
    </record>"""),
    "joint_parameter_also_uncertain": (["parameter 'gain' has its own uncertainty; a joint takes its place"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" value="1">
        <uncertainty distribution="uniform" low="0" high="2"/>
      </parameter>
      <parameter name="k" value="0"/>
      <joint name="pair" kind="normal" parameters="gain k" units="1 1">@@
        <sigma>1 1</sigma>
      </joint>
    </record>"""),
    "joint_units_dimension": (["unit 's' measures time but 'xcg' is dimensionless"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="mass" value="120" unit="t"/>
      <parameter name="xcg" value="0.25"/>
      <joint name="cases" kind="table" parameters="mass xcg" units="t s">@@
        <row>120 0.25</row>
      </joint>
    </record>"""),
    # -- schema-level problems
    "schema_unknown_unit": (["'furlong' is not one of: 1, %, rad, deg"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="furlong"/>@@
    </record>"""),
    "schema_missing_type": (["The attribute 'type' is required but missing"], """
    <record id="s1">@@
    </record>"""),
    "schema_duplicate_id_in_file": (["Duplicate key-sequence ['s1'] in key identity-constraint 'recordId'"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>
    {S}@@
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "schema_id_not_an_identifier": (["attribute 'id': The value 's.1' is not accepted by the pattern"], """
    <record id="s.1" type="t.servo">@@
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>"""),
    "schema_bad_distribution": (["'gaussian' is not one of: uniform, normal, truncnormal, lognormal, choice"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s">
        <uncertainty distribution="gaussian" sigma="0.01"/>@@
      </parameter>
    </record>"""),
    "schema_unexpected_element": (["Element 'comment': This element is not expected"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s"/>
      <comment>not part of the format</comment>@@
    </record>"""),
    "schema_number_not_finite": (["'INF' is not accepted by the pattern"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s" max="INF"/>@@
    </record>"""),
    # xs:double takes 1e309, which overflows to infinity: the loader refuses it
    "record_bound_overflows": (["max is not a finite number: '1e309' is too large"], f"""
    {S}
      <parameter name="time_constant" value="0.1" unit="s" max="1e309"/>@@
    </record>"""),
}

# whole documents: (fragments, text with {catalogue})
# a document whose catalogue declares one type, t.bad, of these lines
ONE_TYPE = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
  <catalogue>
    <type name="t.bad">
{}
    </type>
  </catalogue>
</fesdb>
"""

# a type with an integer parameter and typed, counted, acyclic roles, for the documents below
COUNTED = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
  <catalogue>
    <type name="t.servo"/>
    <type name="t.case">
      <parameter name="count" default="1" min="0" integer="1"/>
      <parameter name="level" default="0"/>
      <role name="base" types="t.case" max="1" acyclic="1"/>
      <role name="servo" types="t.servo t.other.*"/>
    </type>
  </catalogue>
  <table name="t">
"""
END = """
  </table>
</fesdb>
"""

DOCUMENTS: dict[str, tuple[list[str], str]] = {
    "integer_value_a_fraction": (["c1.count: the value (2.5) is not a whole number"], COUNTED + """
    <record id="c1" type="t.case">
      <parameter name="count" value="2.5"/>@@
    </record>""" + END),
    "integer_uncertainty_draws_fractions": (["c1.count: a uniform uncertainty draws fractions"], COUNTED + """
    <record id="c1" type="t.case">
      <parameter name="count" value="1">
        <uncertainty distribution="uniform" low="0" high="2"/>@@
      </parameter>
    </record>""" + END),
    "integer_choice_of_a_fraction": (["c1.count: a value of the choice (1.5) is not a whole number"], COUNTED + """
    <record id="c1" type="t.case">
      <parameter name="count" value="1">
        <uncertainty distribution="choice" values="1 1.5 2"/>@@
      </parameter>
    </record>""" + END),
    "integer_derived_a_fraction": (["c1.count: expression 'level / 2' gives a value that (0.5) is not a whole number"],
                                   COUNTED + """
    <record id="c1" type="t.case">
      <parameter name="level" value="1"/>
      <parameter name="count" expr="level / 2"/>@@
    </record>""" + END),
    "integer_in_a_table_joint": (["'count' is an integer, but a case gives it a fraction"], COUNTED + """
    <record id="c1" type="t.case">
      <parameter name="count" value="1"/>
      <parameter name="level" value="0"/>
      <joint name="cases" kind="table" parameters="count level" units="1 1">@@
        <row>1 0</row>
        <row>2.5 1</row>
      </joint>
    </record>""" + END),
    "integer_linked_to_a_drawn_real": (["c2.count: the parameter is an integer, but it is linked to c1.level, "
                                        "which the runs draw"], COUNTED + """
    <record id="c1" type="t.case">
      <parameter name="level" value="2">
        <uncertainty distribution="uniform" low="1" high="3"/>
      </parameter>
    </record>
    <record id="c2" type="t.case">
      <link parameter="count" to="c1.level"/>@@
    </record>""" + END),
    "integer_derived_from_a_drawn_real": (["c2.count: the parameter is an integer, but it is derived from c1.count"],
                                          COUNTED + """
    <record id="c1" type="t.case">
      <parameter name="count" value="2">
        <uncertainty distribution="choice" values="2 4"/>
      </parameter>
    </record>
    <record id="c2" type="t.case">
      <parameter name="count" expr="c1.count / 2"/>@@
    </record>""" + END),
    "role_link_to_the_wrong_type": (["c1: link 'servo' to 'c2': 'c2' is a t.case, but the role 'servo' of t.case takes "
                                     "a t.servo or a t.other.*"], COUNTED + """
    <record id="c1" type="t.case">
      <link role="servo" to="c2"/>@@
    </record>
    <record id="c2" type="t.case"/>""" + END),
    "role_links_too_many": (["c1: 2 links in the role 'base', but a t.case takes at most 1"], COUNTED + """
    <record id="c1" type="t.case">
      <link role="base" to="c2"/>
      <link role="base" to="c3"/>@@
    </record>
    <record id="c2" type="t.case"/>
    <record id="c3" type="t.case"/>""" + END),
    "role_links_in_a_cycle": (["a cycle of 'base' links: c1 -> c2 -> c3 -> c1"], COUNTED + """
    <record id="c1" type="t.case">
      <link role="base" to="c2"/>@@
    </record>
    <record id="c2" type="t.case">
      <link role="base" to="c3"/>
    </record>
    <record id="c3" type="t.case">
      <link role="base" to="c1"/>
    </record>""" + END),
    "catalogue_integer_default_a_fraction": (["t.bad.n: default 0.5 is not a whole number"],
        ONE_TYPE.format('      <parameter name="n" default="0.5" integer="1"/>@@')),
    "catalogue_integer_with_a_dimension": (["an integer parameter is dimensionless"],
        ONE_TYPE.format('      <parameter name="n" dimension="time" default="1" integer="1"/>@@')),
    "wrong_root": (["root element is <database>"], """<?xml version="1.0" encoding="UTF-8"?>
<database xmlns="urn:fes:fesdb:1" format="1.0" revision="x">@@
</database>
"""),
    "no_namespace": (["root element <fesdb> is without a namespace"], """<?xml version="1.0" encoding="UTF-8"?>
<fesdb format="1.0" revision="x">@@
</fesdb>
"""),
    "truncated": (["not well-formed XML"], """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
{catalogue}  <table name="t">
    <record id="s1" type="t.servo">
      <parameter name="time_constant" value="0.1" un@@"""),
    "catalogue_port_unit_not_si": (["port units are SI: write 'rad', not 'deg'"],
        ONE_TYPE.format('      <input name="command" unit="deg"/>@@')),
    "catalogue_feedthrough_unknown": (["output 'y' feeds through 'v', which is not an input of t.bad"],
        ONE_TYPE.format("""      <input name="u"/>
      <output name="y" feedthrough="v"/>@@""")),
    "catalogue_bound_overflows": (["min is not a finite number: '1e309' is too large"],
        ONE_TYPE.format('      <parameter name="m" dimension="mass" min="1e309"/>@@')),
    "catalogue_default_wrong_shape": (["default has the wrong shape: expected a vector of 3, got a vector of 2"],
        ONE_TYPE.format('      <parameter name="v" shape="3" default="1 2"/>@@')),
}

# folders: name -> {file: (fragments, text)}; the catalogue goes into a.xml
FOLDERS: dict[str, dict[str, tuple[list[str], str]]] = {
    "duplicate_id_across_files": {
        "a.xml": ([], """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
{catalogue}  <table name="t">
    <record id="s1" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
    </record>
  </table>
</fesdb>
"""),
        "b.xml": (["duplicate record id 's1' (first defined at"], """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
  <table name="t">
    <record id="s1" type="t.servo">@@
      <parameter name="time_constant" value="0.2" unit="s"/>
    </record>
  </table>
</fesdb>
"""),
    },
    "duplicate_type_across_files": {
        "a.xml": ([], """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
{catalogue}</fesdb>
"""),
        "b.xml": (["record type 't.matrix' is declared twice"], """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
  <catalogue>
    <type name="t.matrix"/>@@
  </catalogue>
</fesdb>
"""),
    },
}


def _finish(fragments: list[str], text: str) -> str:
    """Replace each '@@' by nothing and put an expect comment for its line after the XML declaration."""
    text = text.replace("{catalogue}", CATALOGUE)
    n_markers = text.count("@@")
    assert n_markers == len(fragments), (n_markers, fragments)
    declaration, rest = text.split("\n", 1) if text.startswith("<?xml") else ("", text)
    lines_before = 1 + len(fragments) if declaration else len(fragments)
    expects, body_lines = [], rest.split("\n")
    marks = [i for i, line in enumerate(body_lines) if "@@" in line]
    for frag, i in zip(fragments, marks):
        assert "--" not in frag
        expects.append(f"<!-- expect {lines_before + i + 1}: {frag} -->")
    body = "\n".join(body_lines).replace("@@", "")
    return "\n".join(([declaration] if declaration else []) + expects + [body])


def main() -> None:
    HERE.mkdir(parents=True, exist_ok=True)
    for name, (fragments, body) in CASES.items():
        text = '<?xml version="1.0" encoding="UTF-8"?>\n' + HEAD + "{catalogue}" + '  <table name="t">' + body + "\n  </table>\n</fesdb>\n"
        (HERE / f"{name}.xml").write_text(_finish(fragments, text), encoding="utf-8")
    for name, (fragments, text) in DOCUMENTS.items():
        (HERE / f"{name}.xml").write_text(_finish(fragments, text), encoding="utf-8")
    for folder, files in FOLDERS.items():
        (HERE / folder).mkdir(exist_ok=True)
        for fname, (fragments, text) in files.items():
            (HERE / folder / fname).write_text(_finish(fragments, text), encoding="utf-8")


if __name__ == "__main__":
    main()
