# mwd-acquisition: every key with its default (flags override: --config, --source, --scenario,
# --rate-hz, --count, --output, --can-interface, --truth-csv, --log-level, --domain-id, --qos-file).
# mwd-config: defaults  (a test compares every value below with the built-in defaults)
log_level: info
bus:
  domain_id: 0
  qos_file: ""                    # empty: the profiles built into the binary
  participant_profile: mwd_participant
source: simulator                 # simulator | hardware
scenario: ""                      # simulator scenario file; empty: the embedded demo scenario
# rate_hz: 10                     # overrides the scenario's rate, or hardware.rate_hz
tools: []                         # simulator: which of the scenario's tools; empty: all
max_samples: 0                    # per tool, then exit; 0: run until stopped
health_interval_s: 5
wait_for_readers_s: 0             # before the first sample, wait up to S s for readers
min_readers: 1                    # ... for this many (solver and recorder: 2)
output: dds                       # dds: the rig's bus | can: the downhole CAN bus (docs/CAN.md)
can:                              # for output: can (the same section as mwd-can-bridge's)
  interface: vcan0
  nodes: {}                       # tool id -> node id 1..127; empty: tool-<n> is node n
  send_timeout_ms: 100            # how long a full transmit queue is waited for
hardware:
  spi_device: /dev/spidev0.0      # ADIS16209, SPI mode 3
  spi_speed_hz: 1000000           # at most 1 MHz
  i2c_device: /dev/i2c-1          # HMC5843
  i2c_address: 0x1E
  tool_id: tool-1
  rate_hz: 10                     # at most 50 Hz (the HMC5843's fastest output rate)
  gain: 1                         # HMC5843 gain code 0..7 (1: +-1.0 Ga, 1300 counts/gauss)
