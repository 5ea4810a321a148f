# metrics/: what a trial says about the arm (issue 13, headless part):
# phases, peaks, joint powers, reach speed and SPARC (metrics.h); the
# workspace hull (workspace.h, Qhull); normative moments (norms.h); car
# controls: posture, demand and capacity (controls.h). One stage per file.
core_sources += files(
  'metrics_input.c',   # names, options, an AdAnalysis as plain arrays
  'signal_stats.c',    # peak, extremes, RMS of one signal
  'joint_power.c',     # rates, hand speed, joint powers
  'phases.c',          # movement phases, speed peaks
  'sparc.c',           # SPARC smoothness (with its FFT)
  'trial_metrics.c',   # all of the above for a trial
  'hull.c',            # 3D convex hull (Qhull), margin of a point
  'workspace.c',       # reach by direction, plane projections, envelope
  'norms.c',           # normative isometric moments, sex and age
  'controls_io.c',     # the car-control library
  'posture.c',         # posture at a control (IK), static demand
  'control_demand.c',  # reachable, demand / capacity, limiting joint
)
