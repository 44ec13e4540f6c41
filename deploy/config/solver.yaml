# mwd-solver: an example config for deploy/rig.sh --config-dir deploy/config.
# Every key is optional; flags override the file (mwd-solver --help).
log_level: info
bus:
  domain_id: 0
  # qos_file: deploy/fastdds/mwd_single_host.xml   # default: the same profiles, built in
solver:
  model: exact                # exact | paper | paper-corrected | eq3
  hemisphere: from-dip        # upper | lower | from-dip (two-axis inclinometer)
  toolface_switch_deg: 2.0    # magnetic toolface below this inclination (the paper's)
  toolface_hysteresis_deg: 0.25
  tools: []                   # the rig's allow-list, exact ids; empty: serve every tool on
                              # the bus (other ids refused below the reader, counted)
  tool_idle_timeout_s: 600    # a tool with no sample for this long is released (docs/RIG.md)
  # journal: mwd-solver.journal  # the solution journal: the newest solutions kept across a
                              # kill (docs/RIG.md); relative to this file; one per solver. The
                              # systemd unit gives --journal /var/lib/mwd/mwd-solver.journal
  journal_solutions: 65536    # its slots, 256 bytes each (16 MiB): 500 per tool for 131 tools
  health_interval_ms: 1000
reference:                    # the site's geomagnetic reference (docs/FIELD.md)
  # A geomagnetic model at the site gives total field, dip and declination at each sample's
  # date; a value typed below overrides the model's (remove those the model is to give):
  # model: wmm2025            # wmm2025 | wmm2020
  # latitude_deg: 60.4        # geodetic, WGS-84
  # longitude_deg: 5.3        # east positive
  # height_m: 0               # above the ellipsoid
  total_field_nT: 50000
  dip_deg: 60
  declination_deg: 0          # true = magnetic + declination (east positive)
  grid_convergence_deg: 0     # grid = true - convergence (always typed)
qc:
  total_field_tolerance_nT: 300
  dip_tolerance_deg: 0.45
mounting:                     # sensor axes to tool axes
  inclinometer: "+x,+y,+z"
  magnetometer: "+x,+y,+z"
# calibrations:               # per tool, a file from mwd-calibrate (relative to this file)
#   tool-1: tool-1.calibration.json
survey:
  enabled: true
  window_samples: 50
  max_gravity_spread_g: 0.002
  max_field_spread_nT: 150
