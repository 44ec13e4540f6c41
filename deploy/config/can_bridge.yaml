# mwd-can-bridge: an example config. Every key is optional; flags override the file
# (mwd-can-bridge --help). The `can:` section is the same as mwd-acquisition's.
log_level: info
bus:
  domain_id: 0
can:
  interface: vcan0
  nodes: {tool-1: 1}          # tool id -> node id 1..127; empty: tool-<n> is node n
  reorder_window: 2           # sequences per node open at once (1..16)
  reconnect_interval_ms: 500  # how often a failed or down interface is retried
  kernel_filters: true        # CAN_RAW_FILTER: read only the configured nodes' frames
health_interval_ms: 5000
