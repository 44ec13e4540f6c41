# mwd-gateway: every key with its default, but the device and the log store, which have none.
# Flags override the file (mwd-gateway --help).
# mwd-config: defaults except serial.device, log_store.path  (a test compares the rest)
log_level: info
bus:
  domain_id: 0
  # qos_file: deploy/fastdds/mwd_single_host.xml   # default: the same profiles, built in
  # reader_profiles: {mwd/attitude: mwd/attitude.reader}   # the gateway's default (live only:
  #   it reads the solver's kept history, mwd/attitude_history, only to catch up)
health_interval_ms: 1000
serial:
  device: /dev/ttyUSB0        # required (or --device)
  baud: 9600                  # 300 ... 921600; a frame takes 7.29 ms at 9600 8N1
  data_bits: 8
  parity: none                # none | even | odd
  stop_bits: 1
  header: 0xFF                # the frame header; must have a nibble above 9
  tool_id: tool-1             # the one tool the legacy line carries
  min_interval_ms: 0          # 0: one frame per frame time; more: a slower line
  reject_suspect: false       # true: no frames while field/dip/hemisphere QC flags are set
  write_timeout_ms: 250       # a write not done by then is an error; the stale output is dropped
  max_age_ms: 2000            # attitudes older on arrival are logged, not framed; 0: no limit
log_store:
  path: attitude.sqlite       # required (or --log-store); relative to this file
  batch_size: 256
  flush_interval_ms: 200
  max_backlog: 1000000        # attitudes held while the store cannot write; beyond, the oldest
                              # are shed, counted and reported (docs/RIG.md, full disks)
wits:                         # WITS level 0 (docs/WITS.md); --wits-device / --wits-tcp-port
  enabled: false
  device: ""                  # a second serial device (with baud, data_bits, parity, stop_bits)
  tcp_port: -1                # or a TCP port WITS clients connect to (0: any free port)
  tcp_bind: 0.0.0.0
  decimals: 2
  live_interval_ms: 1000      # live toolface at most this often
  heartbeat_interval_ms: 30000  # at most 30000
  well_id: MWD                # sent in the heartbeat (item 0101)
  items:                      # WITS item numbers; 0: not sent
    survey_measured_depth: 708
    survey_vertical_depth: 709
    survey_inclination: 713
    survey_azimuth: 715
    survey_magnetic_toolface: 716
    survey_gravity_toolface: 717
    survey_north: 718
    survey_east: 719
    survey_dogleg_severity: 720
    live_gravity_toolface: 717
    live_magnetic_toolface: 716
    heartbeat: 101
  tie_on: {md: 0, inc: 0, azi: 0, tvd: 0, north: 0, east: 0}  # where the trajectory starts
