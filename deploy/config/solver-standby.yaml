# mwd-solver as the hot standby of the rig's primary solver (docs/RIG.md, "A hot-standby
# solver"): the same config as solver.yaml, with these differences. Every participant of such a
# rig has `bus: ownership: exclusive` (a shared reader does not match an exclusive writer).
log_level: info
bus:
  domain_id: 0
  ownership: exclusive        # the rig's: on every service's file (or --ownership exclusive)
  ownership_strength: 10      # the primary's is higher (e.g. 20): its attitudes are taken
solver:
  instance_name: mwd-solver-standby   # its own name on the health topic
  model: exact
  hemisphere: from-dip
  health_interval_ms: 1000
reference:                    # the site's, as the primary's
  total_field_nT: 50000
  dip_deg: 60
  declination_deg: 0
  grid_convergence_deg: 0
