<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>Record types of the generic block library (fes.blocks): sources, noise, algebra, non-smooth
    elements, linear dynamics, delays and lookup tables. Generic blocks do not know the unit of the signal
    they carry, so their signal-valued parameters are dimensionless in SI: write an angle limit as
    expr="deg(25)" with unit="1", and a rate as expr="deg(25)" with unit="1/s". Every real parameter may
    differ per run, except those that fix a size (n of a mux) and sample times. A sample_time of 0 means the
    engine's base step.</description>
  <catalogue>
    <description>The generic blocks every model is built from.</description>

    <!-- ================================================================ sources -->
    <type name="source.constant">
      <description>A constant signal.</description>
      <parameter name="value" default="0"><description>The output.</description></parameter>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="source.step">
      <description>A step from initial to final at step_time; held, so it acts from the first base step at
        or after step_time.</description>
      <parameter name="step_time" dimension="time" default="1"><description>When the step happens.</description></parameter>
      <parameter name="initial" default="0"><description>Value before the step.</description></parameter>
      <parameter name="final" default="1"><description>Value from the step on.</description></parameter>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="source.ramp">
      <description>y = initial + slope * max(t - start_time, 0).</description>
      <parameter name="slope" dimension="per_time" default="1"><description>Signal units per second.</description></parameter>
      <parameter name="start_time" dimension="time" default="0"><description>When the ramp starts.</description></parameter>
      <parameter name="initial" default="0"><description>Value before the start.</description></parameter>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="source.doublet">
      <description>bias + amplitude for width seconds from start_time, then bias - amplitude for width
        seconds, then bias; held.</description>
      <parameter name="amplitude" default="1"><description>Height of each half.</description></parameter>
      <parameter name="start_time" dimension="time" default="1"><description>Start of the first half.</description></parameter>
      <parameter name="width" dimension="time" default="1" min="0"><description>Duration of each half (> 0).</description></parameter>
      <parameter name="bias" default="0"><description>Value outside the doublet.</description></parameter>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="source.multistep">
      <description>A staircase: initial before times[0], levels[i] from times[i] on (a 3-2-1-1 input);
        held.</description>
      <parameter name="times" dimension="time" shape="n"><description>Switching times, strictly increasing.</description></parameter>
      <parameter name="levels" shape="n"><description>Value from each switching time on.</description></parameter>
      <parameter name="initial" default="0"><description>Value before the first switch.</description></parameter>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="source.sine">
      <description>y = bias + amplitude * sin(2 pi frequency t + phase).</description>
      <parameter name="amplitude" default="1"/>
      <parameter name="frequency" dimension="frequency" default="1" min="0"/>
      <parameter name="phase" dimension="angle" default="0"/>
      <parameter name="bias" default="0"/>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="source.chirp">
      <description>A sweep from f0 to f1 over duration seconds from start_time: y = bias + amplitude *
        sin(phi), with a linear or logarithmic (exponential) instantaneous frequency; bias outside the
        sweep.</description>
      <parameter name="amplitude" default="1"/>
      <parameter name="f0" dimension="frequency" default="0.1" min="0"><description>Start frequency.</description></parameter>
      <parameter name="f1" dimension="frequency" default="2" min="0"><description>End frequency.</description></parameter>
      <parameter name="start_time" dimension="time" default="0"/>
      <parameter name="duration" dimension="time" default="10" min="0"><description>Length of the sweep (> 0).</description></parameter>
      <parameter name="method" kind="text" choices="linear logarithmic" default="linear"/>
      <parameter name="bias" default="0"/>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <!-- ================================================================ noise -->
    <type name="noise.gaussian">
      <description>Discrete white Gaussian noise, one seeded stream per run (seed, run index, record id); a
        new sample every sample_time, held in between. sigma is the standard deviation of each sample.
        Zero noise (output = mean) in a nominal run.</description>
      <parameter name="mean" default="0"/>
      <parameter name="sigma" default="1" min="0"/>
      <parameter name="sample_time" dimension="time" default="0" min="0"/>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="noise.uniform">
      <description>Discrete white noise uniform on [low, high), one seeded stream per run; a new sample every
        sample_time, held in between. Outputs the middle of the interval in a nominal run.</description>
      <parameter name="low" default="-1"/>
      <parameter name="high" default="1"/>
      <parameter name="sample_time" dimension="time" default="0" min="0"/>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <!-- ================================================================ algebra -->
    <type name="math.gain">
      <description>y = k u.</description>
      <parameter name="k" default="1"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>

    <type name="math.matrix_gain">
      <description>y = K u with K a p x m matrix.</description>
      <parameter name="K" shape="p m"/>
      <input name="u" unit="any" shape="m"/>
      <output name="y" unit="any" shape="p" feedthrough="u"/>
    </type>

    <type name="math.sum">
      <description>y = s1 in1 + s2 in2 + ... with one sign character per input in signs (++, +-, +--).</description>
      <parameter name="signs" kind="text" default="++"/>
      <input name="in*" unit="any"/>
      <output name="y" unit="any" feedthrough="in*"/>
    </type>

    <type name="math.product">
      <description>y = in1 op2 in2 op3 in3 ... with one character per input in ops: * multiplies, / divides
        (a first / takes the reciprocal of in1).</description>
      <parameter name="ops" kind="text" default="**"/>
      <input name="in*" unit="any"/>
      <output name="y" unit="any" feedthrough="in*"/>
    </type>

    <type name="math.mux">
      <description>Scalar inputs in1 .. in{n} stacked into the vector y.</description>
      <parameter name="n" default="2" min="1" integer="1"><description>Number of inputs.</description></parameter>
      <input name="in*" unit="any"/>
      <output name="y" unit="any" shape="n" feedthrough="in*"/>
    </type>

    <type name="math.demux">
      <description>The vector u split into the scalar outputs y1 .. y{n}.</description>
      <parameter name="n" default="2" min="1" integer="1"><description>Number of elements.</description></parameter>
      <input name="u" unit="any" shape="n"/>
      <output name="y*" unit="any" feedthrough="u"/>
    </type>

    <!-- ================================================================ non-smooth elements -->
    <type name="nonlinear.saturation">
      <description>y = min(max(u, lower), upper); the limits may be dissymmetric.</description>
      <parameter name="lower" default="-1"/>
      <parameter name="upper" default="1"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>

    <type name="nonlinear.rate_limiter">
      <description>The output follows u, moving at most rate * sample_time up and falling_rate * sample_time
        down per sample (exactly u when within reach); held between samples. Starts at initial, or at the
        scenario's operating point.</description>
      <parameter name="rate" dimension="per_time" min="0"><description>Largest rising rate (signal units per second, > 0).</description></parameter>
      <parameter name="falling_rate" dimension="per_time" default="0" min="0"><description>Largest falling rate; 0: the same as rate.</description></parameter>
      <parameter name="initial" default="0"/>
      <parameter name="sample_time" dimension="time" default="0" min="0"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>

    <type name="nonlinear.switch">
      <description>y = u1 where control passes the criterion (ge: control >= threshold, gt: control >
        threshold, ne: control != threshold), else u2; evaluated at major steps.</description>
      <parameter name="criterion" kind="text" choices="ge gt ne" default="ge"/>
      <parameter name="threshold" default="0"/>
      <input name="u1" unit="any"/>
      <input name="control" unit="any"/>
      <input name="u2" unit="any"/>
      <output name="y" unit="any" feedthrough="u1 control u2"/>
    </type>

    <type name="nonlinear.latch">
      <description>Set-reset latch: q becomes 1 when set > 0.5 and stays 1 until reset > 0.5; priority says
        which wins when both are active.</description>
      <parameter name="priority" kind="text" choices="reset set" default="reset"/>
      <parameter name="initial" default="0" min="0" max="1" integer="1"><description>0 or 1.</description></parameter>
      <input name="set" unit="any"/>
      <input name="reset" unit="any"/>
      <output name="q" unit="any" feedthrough="set reset"/>
    </type>

    <!-- ================================================================ linear dynamics -->
    <type name="dynamics.lag">
      <description>First-order lag tau dy/dt = gain u - y (no direct feedthrough). Starts at initial, or at
        the scenario's operating point.</description>
      <parameter name="tau" dimension="time" min="0"><description>Time constant (> 0).</description></parameter>
      <parameter name="gain" default="1"><description>Static gain.</description></parameter>
      <parameter name="initial" default="0"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough=""/>
    </type>

    <type name="dynamics.state_space">
      <description>dx/dt = A x + B u, y = C x + D u; matrices may differ per run (a batch of plants). y reads
        u directly only when D is non-zero. The state starts at x0, or at the steady state -A^-1 B u0 when
        the scenario gives an operating point u0.</description>
      <parameter name="A" shape="n n"/>
      <parameter name="B" shape="n m"/>
      <parameter name="C" shape="p n"/>
      <parameter name="D" shape="p m" default="0"><description>Feedthrough matrix; 0: a zero matrix.</description></parameter>
      <parameter name="x0" shape="n" default="0"><description>Initial state; 0: zeros.</description></parameter>
      <input name="u" unit="any" shape="m"/>
      <output name="y" unit="any" shape="p" feedthrough="u"/>
    </type>

    <type name="dynamics.discrete_state_space">
      <description>x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] at sample_time; held between
        samples.</description>
      <parameter name="A" shape="n n"/>
      <parameter name="B" shape="n m"/>
      <parameter name="C" shape="p n"/>
      <parameter name="D" shape="p m" default="0"><description>Feedthrough matrix; 0: a zero matrix.</description></parameter>
      <parameter name="x0" shape="n" default="0"><description>Initial state; 0: zeros.</description></parameter>
      <parameter name="sample_time" dimension="time" default="0" min="0"/>
      <input name="u" unit="any" shape="m"/>
      <output name="y" unit="any" shape="p" feedthrough="u"/>
    </type>

    <type name="dynamics.transfer_function">
      <description>SISO transfer function num(s) / den(s), coefficients in descending powers of s, realised in
        controllable canonical form by python-control (len(den) - 1 states); proper, leading coefficient of
        den non-zero.</description>
      <parameter name="num" shape="n_num"/>
      <parameter name="den" shape="n_den"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>

    <!-- ================================================================ delays -->
    <type name="delay.transport">
      <description>y(t) = u(t - delay) in whole samples of sample_time (a ring buffer in the discrete state);
        initial until the buffer fills. rounding nearest rounds the delay to the nearest sample, exact
        refuses a delay that is not a whole number of samples. A zero delay passes u through.</description>
      <parameter name="delay" dimension="time" min="0"/>
      <parameter name="initial" default="0"/>
      <parameter name="sample_time" dimension="time" default="0" min="0"/>
      <parameter name="rounding" kind="text" choices="nearest exact" default="nearest"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>

    <type name="delay.zoh">
      <description>Zero-order hold: samples u every sample_time and holds it.</description>
      <parameter name="sample_time" dimension="time" default="0" min="0"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>

    <!-- ================================================================ lookup tables -->
    <type name="lookup.table1d">
      <description>y = f(u) by linear interpolation; outside the breakpoints clamp holds the edge value
        (numpy.interp), linear extends the edge segments.</description>
      <parameter name="breakpoints" shape="n"><description>Strictly increasing, at least 2.</description></parameter>
      <parameter name="values" shape="n"/>
      <parameter name="extrapolation" kind="text" choices="clamp linear" default="clamp"/>
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>

    <type name="lookup.table2d">
      <description>y = f(u1, u2) by bilinear interpolation of table over the grid x1 x x2; clamp or linear
        extrapolation.</description>
      <parameter name="x1" shape="n1"/>
      <parameter name="x2" shape="n2"/>
      <parameter name="table" shape="n1 n2"/>
      <parameter name="extrapolation" kind="text" choices="clamp linear" default="clamp"/>
      <input name="u1" unit="any"/>
      <input name="u2" unit="any"/>
      <output name="y" unit="any" feedthrough="u1 u2"/>
    </type>

    <type name="lookup.table3d">
      <description>y = f(u1, u2, u3) by trilinear interpolation of table over the grid x1 x x2 x x3; clamp or
        linear extrapolation.</description>
      <parameter name="x1" shape="n1"/>
      <parameter name="x2" shape="n2"/>
      <parameter name="x3" shape="n3"/>
      <parameter name="table" shape="n1 n2 n3"/>
      <parameter name="extrapolation" kind="text" choices="clamp linear" default="clamp"/>
      <input name="u1" unit="any"/>
      <input name="u2" unit="any"/>
      <input name="u3" unit="any"/>
      <output name="y" unit="any" feedthrough="u1 u2 u3"/>
    </type>
  </catalogue>
</fesdb>
