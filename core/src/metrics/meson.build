# metrics/: what a trial says about the arm (issue 13, headless part):
# phases, peaks, joint powers, reach speed and SPARC (metrics.h); the
# workspace hull (workspace.h, Qhull); normative moments (norms.h); car
# controls: posture, demand and capacity (controls.h). One stage per file.
core_sources += files(
)
