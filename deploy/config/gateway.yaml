# mwd-gateway: an example config (every key shown with its default, but the device).
# Flags override the file (mwd-gateway --help). A unit test reads this file.
log_level: info
bus:
  domain_id: 0
  # qos_file: deploy/fastdds/mwd_single_host.xml   # default: the same profiles, built in
  # reader_profiles: {mwd/attitude: mwd/attitude.history.reader}   # the gateway's default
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
