# mwd-dashboard: the driller's web page and the Foxglove WebSocket server (docs/DASHBOARD.md).
# Every key with its default. Flags override the file (mwd-dashboard --help).
log_level: info
bus:
  domain_id: 0
  # qos_file: deploy/fastdds/mwd_single_host.xml   # default: the same profiles, built in
dashboard:
  listen: 127.0.0.1:8080      # 0.0.0.0:8080 opens it to the rig network; port 0: any free port
  north: true                 # the azimuth shown: magnetic | true | grid
  vs_azimuth_deg: 0           # the vertical section's azimuth
  browser_rate_hz: 10         # page updates per second (attitudes decimated per tool)
  max_clients: 64             # connections served at once; more get HTTP 503
  max_message_bytes: 65536    # a larger client frame closes the connection (1009)
  queue_messages: 256         # per client; when full the oldest is dropped and counted
  client_buffer_bytes: 1048576  # unsent bytes per client before its queue holds
  stall_timeout_s: 10         # a client whose queue has not emptied for this long is dropped
