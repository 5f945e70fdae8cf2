<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>Record types of the aircraft models (fes.aircraft), the wind and turbulence (fes.aircraft.turbulence),
    the trimmed initial conditions and the flight-envelope grids of linear plants (fes.analysis).</description>
  <catalogue>
    <description>The nonlinear aircraft, its atmosphere and its analysis records.</description>

    <!-- ================================================================ RCAM -->
    <type name="aircraft.rcam">
      <description>GARTEUR RCAM, the open twin-engine civil transport: a nonlinear rigid body with 14 states
        per run (u v w p q r phi theta psi north east altitude eng1 eng2), ISA or constant density, four
        aileron panels, all-moving tailplane, rudder, two engines with a first-order thrust lag, and wind
        acting through the air-relative velocity. Positions are in RCAM's frame Fm (x aft, y right, z up) and
        are used as RCAM's equations use them (the check values of the trim confirm it). Aileron panel
        convention: order li lo ri ro, each deflection positive trailing edge down; RCAM's aileron is
        dA = sum w_i s_i delta_i with s = (-1, -1, +1, +1), so (-d, -d, +d, +d) is RCAM's dA = d (rolls
        left). Each panel also yaws (Cn_i = panel_yaw_ratio_i x Cl_i, Cl_i its share of RCAM's rolling
        moment) and drags (dCD_i = panel_drag_i |delta_i| at the spanwise station y_i); with those two
        zero the model is RCAM exactly.</description>
      <!-- mass and inertia -->
      <parameter name="mass" dimension="mass" min="1">
        <description>Aircraft mass.</description>
      </parameter>
      <parameter name="inertia" dimension="inertia" shape="3 3">
        <description>Inertia tensor about the CG, body axes (RCAM: mass x a fixed matrix).</description>
      </parameter>
      <parameter name="gravity" dimension="acceleration" min="0">
        <description>Gravity (RCAM uses 9.81 m/s^2; it also scales the thrust: F_i = throttle_i m g).</description>
      </parameter>
      <!-- geometry -->
      <parameter name="cbar" dimension="length" min="0.01">
        <description>Mean aerodynamic chord.</description>
      </parameter>
      <parameter name="wing_area" dimension="area" min="0.01"/>
      <parameter name="tail_area" dimension="area" min="0"/>
      <parameter name="tail_arm" dimension="length" min="0">
        <description>Distance from the aerodynamic centre of the tail to the CG (l_t).</description>
      </parameter>
      <parameter name="wingspan" dimension="length" min="0.01">
        <description>Wingspan b (not in RCAM; used by the rotational turbulence).</description>
      </parameter>
      <parameter name="xcg" min="-1" max="2">
        <description>CG x position in Fm, fraction of cbar (the uncertain parameter; cg_position derives from it).</description>
      </parameter>
      <parameter name="ycg" default="0" min="-1" max="1"><description>CG y position, fraction of cbar.</description></parameter>
      <parameter name="zcg" min="-1" max="1"><description>CG z position in Fm, fraction of cbar.</description></parameter>
      <parameter name="cg_position" dimension="length" shape="3">
        <description>CG position (Xcg, Ycg, Zcg) in Fm.</description>
      </parameter>
      <parameter name="ac_position" dimension="length" shape="3">
        <description>Aerodynamic centre position (Xac, Yac, Zac) in Fm.</description>
      </parameter>
      <parameter name="engine_position" dimension="length" shape="2 3">
        <description>Thrust application point of each engine in Fm, one row per engine.</description>
      </parameter>
      <!-- lift -->
      <parameter name="lift_slope" dimension="per_angle">
        <description>Wing-body lift slope n of CL_wb = n (alpha - alpha_zero_lift), up to alpha_switch.</description>
      </parameter>
      <parameter name="alpha_zero_lift" dimension="angle"/>
      <parameter name="alpha_switch" dimension="angle">
        <description>Angle of attack where the post-stall cubic takes over (the trim's stall limit).</description>
      </parameter>
      <parameter name="poststall" shape="4">
        <description>Coefficients a3 a2 a1 a0 of CL_wb = a3 alpha^3 + a2 alpha^2 + a1 alpha + a0 (alpha in rad).</description>
      </parameter>
      <parameter name="downwash_slope">
        <description>d(epsilon)/d(alpha): epsilon = downwash_slope (alpha - alpha_zero_lift).</description>
      </parameter>
      <parameter name="tail_lift_slope" dimension="per_angle">
        <description>Tail lift slope: CL_t = tail_lift_slope (tail_area / wing_area) alpha_t.</description>
      </parameter>
      <parameter name="tail_rate_factor">
        <description>Factor of the pitch-rate term of the tail's angle of attack: alpha_t = alpha - epsilon + dT +
          tail_rate_factor q l_t / V.</description>
      </parameter>
      <!-- drag and side force -->
      <parameter name="cd0">
        <description>CD = cd0 + cd_k (cd_alpha alpha + cd_offset)^2.</description>
      </parameter>
      <parameter name="cd_k"/>
      <parameter name="cd_alpha" dimension="per_angle"/>
      <parameter name="cd_offset"/>
      <parameter name="cy_beta" dimension="per_angle">
        <description>CY = cy_beta beta + cy_rudder dR.</description>
      </parameter>
      <parameter name="cy_rudder" dimension="per_angle"/>
      <!-- moments -->
      <parameter name="cl_beta" dimension="per_angle">
        <description>Rolling moment due to sideslip, about the aerodynamic centre.</description>
      </parameter>
      <parameter name="cm0">
        <description>Pitching moment: cm0 + cm_alpha (alpha - epsilon).</description>
      </parameter>
      <parameter name="cm_alpha" dimension="per_angle"/>
      <parameter name="cn_beta" dimension="per_angle">
        <description>Yawing moment due to sideslip: cn_beta (1 - alpha / cn_beta_alpha) beta.</description>
      </parameter>
      <parameter name="cn_beta_alpha" dimension="angle"/>
      <parameter name="rate_derivatives" shape="3 3">
        <description>Dx: moment coefficients (roll, pitch, yaw rows) per body rate normalised by cbar / V.</description>
      </parameter>
      <parameter name="control_derivatives" dimension="per_angle" shape="3 3">
        <description>Du: moment coefficients (roll, pitch, yaw rows) per aileron dA, tailplane dT, rudder dR.</description>
      </parameter>
      <!-- engines -->
      <parameter name="engine_time_constant" dimension="time" min="0.001">
        <description>First-order lag from the throttle input to the thrust.</description>
      </parameter>
      <!-- aileron panels -->
      <parameter name="panel_roll_share" shape="4">
        <description>Share w_i of RCAM's aileron effectiveness per panel (li lo ri ro); each side sums to 1/2.</description>
      </parameter>
      <parameter name="panel_yaw_ratio" shape="4">
        <description>Adverse yaw per panel: Cn_i = panel_yaw_ratio_i x Cl_i (negative: the yaw opposes the roll).</description>
      </parameter>
      <parameter name="panel_drag" dimension="per_angle" shape="4">
        <description>Drag coefficient per panel per radian of |deflection|.</description>
      </parameter>
      <parameter name="panel_span_station" dimension="length" shape="4">
        <description>Spanwise station of each panel's drag (right positive).</description>
      </parameter>
      <!-- air -->
      <parameter name="density_model" kind="text" choices="isa constant" default="isa">
        <description>isa: ISA density at altitude; constant: rho0 everywhere (RCAM's own check values).</description>
      </parameter>
      <parameter name="rho0" dimension="density" default="1.225" min="0.01"/>
      <!-- validity envelope and trim limits -->
      <parameter name="envelope_tas" dimension="speed" shape="2">
        <description>Validity envelope: lowest and highest true airspeed.</description>
      </parameter>
      <parameter name="envelope_altitude" dimension="length" shape="2"/>
      <parameter name="envelope_mass" dimension="mass" shape="2"/>
      <parameter name="envelope_xcg" shape="2">
        <description>CG x position range, fraction of cbar.</description>
      </parameter>
      <parameter name="envelope_zcg" shape="2">
        <description>CG z position range, fraction of cbar.</description>
      </parameter>
      <parameter name="limits_aileron" dimension="angle" shape="2">
        <description>Range of RCAM's aileron dA a trim may use.</description>
      </parameter>
      <parameter name="limits_elevator" dimension="angle" shape="2"/>
      <parameter name="limits_rudder" dimension="angle" shape="2"/>
      <parameter name="limits_throttle" dimension="angle" shape="2">
        <description>Throttle range in RCAM's units (radians; thrust = throttle m g).</description>
      </parameter>
      <!-- start without an operating point -->
      <parameter name="trim_tas" dimension="speed" default="80" min="1">
        <description>Without an initial condition in the scenario, the block starts trimmed in straight and
          level flight at this airspeed (80 m/s, the GARTEUR design speed) ...</description>
      </parameter>
      <parameter name="trim_altitude" dimension="length" default="304.8">
        <description>... and this altitude (1000 ft).</description>
      </parameter>
      <input name="ail_li" unit="rad"><description>Left inboard aileron panel, trailing edge down positive.</description></input>
      <input name="ail_lo" unit="rad"><description>Left outboard aileron panel.</description></input>
      <input name="ail_ri" unit="rad"><description>Right inboard aileron panel.</description></input>
      <input name="ail_ro" unit="rad"><description>Right outboard aileron panel.</description></input>
      <input name="elevator" unit="rad"><description>RCAM's all-moving tailplane dT, trailing edge down positive.</description></input>
      <input name="rudder" unit="rad"><description>Rudder dR, trailing edge left positive.</description></input>
      <input name="throttle1" unit="rad"><description>Throttle of engine 1 (left), RCAM units.</description></input>
      <input name="throttle2" unit="rad"><description>Throttle of engine 2 (right), RCAM units.</description></input>
      <input name="wind" shape="3" unit="m/s"><description>Steady wind, north-east-down axes.</description></input>
      <input name="gust" shape="3" unit="m/s"><description>Gust and turbulence velocity, body axes.</description></input>
      <input name="gust_rates" shape="3" unit="rad/s"><description>Rotational turbulence, subtracted from the body rates.</description></input>
      <output name="u" unit="m/s" feedthrough=""><description>Body x velocity over the ground.</description></output>
      <output name="v" unit="m/s" feedthrough=""/>
      <output name="w" unit="m/s" feedthrough=""/>
      <output name="p" unit="rad/s" feedthrough=""><description>Roll rate.</description></output>
      <output name="q" unit="rad/s" feedthrough=""><description>Pitch rate.</description></output>
      <output name="r" unit="rad/s" feedthrough=""><description>Yaw rate.</description></output>
      <output name="phi" unit="rad" feedthrough=""><description>Bank angle.</description></output>
      <output name="theta" unit="rad" feedthrough=""><description>Pitch attitude.</description></output>
      <output name="psi" unit="rad" feedthrough=""><description>Heading.</description></output>
      <output name="north" unit="m" feedthrough=""/>
      <output name="east" unit="m" feedthrough=""/>
      <output name="altitude" unit="m" feedthrough=""/>
      <output name="eng1" unit="rad" feedthrough=""><description>Engine 1 effective throttle after the thrust lag.</description></output>
      <output name="eng2" unit="rad" feedthrough=""/>
      <output name="state" shape="14" unit="1" feedthrough=""><description>The state vector in the order above.</description></output>
      <output name="alpha" unit="rad" feedthrough="wind gust gust_rates"><description>Angle of attack.</description></output>
      <output name="beta" unit="rad" feedthrough="wind gust gust_rates"><description>Sideslip.</description></output>
      <output name="tas" unit="m/s" feedthrough="wind gust gust_rates"><description>True airspeed.</description></output>
      <output name="cas" unit="m/s" feedthrough="wind gust gust_rates"><description>Calibrated airspeed (ISA).</description></output>
      <output name="mach" unit="1" feedthrough="wind gust gust_rates"/>
      <output name="nx" unit="1" feedthrough="ail_li ail_lo ail_ri ail_ro elevator rudder wind gust gust_rates">
        <description>Load factor along body x: (aerodynamic + thrust force) / (m g).</description>
      </output>
      <output name="ny" unit="1" feedthrough="ail_li ail_lo ail_ri ail_ro elevator rudder wind gust gust_rates"/>
      <output name="nz" unit="1" feedthrough="ail_li ail_lo ail_ri ail_ro elevator rudder wind gust gust_rates">
        <description>Load factor along body z, positive up: 1 in level flight.</description>
      </output>
      <output name="gamma" unit="rad" feedthrough=""><description>Flight path angle over the ground.</description></output>
      <output name="track" unit="rad" feedthrough=""><description>Ground track from north.</description></output>
      <output name="ground_speed" unit="m/s" feedthrough=""/>
      <role name="source" types="reference.document"><description>The documents the constants come from.</description></role>
    </type>

    <!-- ================================================================ wind -->
    <type name="atmosphere.wind">
      <description>Steady wind, MIL-F-8785C Dryden turbulence (translational and rotational, body axes) and a
        MIL-F-8785C discrete 1 - cosine gust; a held block at the base step, one seeded noise stream per run.
        Link its outputs to the aircraft's ports of the same names, and its inputs to the aircraft's true
        airspeed and altitude.</description>
      <parameter name="turbulence" kind="text" choices="none light moderate severe" default="none">
        <description>Dryden intensity: W20 = 15 / 30 / 45 kt at low altitude, probability of exceedance
          1e-2 / 1e-3 / 1e-5 above 2000 ft.</description>
      </parameter>
      <parameter name="wingspan" dimension="length" default="44.8" min="0.01">
        <description>Wingspan of the aircraft (the rotational turbulence's scales).</description>
      </parameter>
      <parameter name="wind_speed" dimension="speed" default="0" min="0"/>
      <parameter name="wind_direction" dimension="angle" default="0">
        <description>Direction the steady wind blows from, clockwise from north.</description>
      </parameter>
      <parameter name="gust_start" dimension="time" default="0" min="0">
        <description>Onset of the discrete gust.</description>
      </parameter>
      <parameter name="gust_amplitude" dimension="speed" shape="3" default="0">
        <description>Discrete gust amplitude V_m along body x, y, z.</description>
      </parameter>
      <parameter name="gust_length" dimension="length" shape="3" default="100" min="0.1">
        <description>Discrete gust length d_m along each axis: distance flown to reach V_m.</description>
      </parameter>
      <parameter name="gust_shape" kind="text" choices="hold pulse" default="hold">
        <description>hold: MIL-F-8785C, the gust stays at V_m after d_m; pulse: it returns to zero at 2 d_m.</description>
      </parameter>
      <input name="tas" unit="m/s"><description>True airspeed of the aircraft.</description></input>
      <input name="altitude" unit="m"><description>Altitude of the aircraft above ground.</description></input>
      <output name="wind" shape="3" unit="m/s" feedthrough=""><description>Steady wind, north-east-down.</description></output>
      <output name="gust" shape="3" unit="m/s" feedthrough=""><description>Turbulence plus discrete gust, body axes.</description></output>
      <output name="gust_rates" shape="3" unit="rad/s" feedthrough=""><description>Rotational turbulence p_g q_g r_g.</description></output>
      <role name="source" types="reference.document"/>
    </type>

    <!-- ================================================================ initial condition -->
    <type name="initial.trim">
      <description>A trimmed initial condition: each run of a batch starts in steady flight at this airspeed,
        altitude, flight path angle and turn rate, trimmed for its own sampled aircraft parameters (mass,
        CG). The aircraft is the record linked in the role "aircraft". A point outside the aircraft's
        validity envelope, or one without a trim, stops the assembly with the reason.</description>
      <parameter name="tas" dimension="speed" min="1"><description>True airspeed.</description></parameter>
      <parameter name="altitude" dimension="length"/>
      <parameter name="gamma" dimension="angle" default="0"><description>Flight path angle, climb positive.</description></parameter>
      <parameter name="turn_rate" dimension="angular_rate" default="0"><description>Turn rate, right positive.</description></parameter>
      <parameter name="heading" dimension="angle" default="0"/>
      <parameter name="lateral" kind="text" choices="auto wings_level zero_sideslip coordinated" default="auto">
        <description>Lateral trim condition; auto: wings level when straight, coordinated (ny = 0) in a turn.</description>
      </parameter>
      <role name="aircraft" types="aircraft.*" max="1"/>
    </type>

    <!-- ================================================================ plant grid -->
    <type name="analysis.envelope_grid">
      <description>A flight-envelope grid of linear plants: every combination of true airspeed, altitude,
        mass and CG position (not Mach x CAS x altitude, which over-determines the point), trimmed in
        straight and level flight and linearised. Points outside the aircraft's validity envelope or without
        a trim are dropped with their reason counted. The aircraft is the record linked in the role
        "aircraft".</description>
      <parameter name="tas" dimension="speed" shape="n_tas"/>
      <parameter name="altitude" dimension="length" shape="n_altitude"/>
      <parameter name="mass" dimension="mass" shape="n_mass"/>
      <parameter name="xcg" shape="n_xcg"><description>CG x position, fraction of cbar.</description></parameter>
      <parameter name="gamma" dimension="angle" default="0"><description>Flight path angle of every point.</description></parameter>
      <role name="aircraft" types="aircraft.*" max="1"/>
    </type>
  </catalogue>
</fesdb>
