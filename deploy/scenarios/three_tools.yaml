# Three simulated tools on one rig, each with its own program (format:
# services/acquisition/README.md). Noise seeds are derived from `seed` and each tool id.
rate_hz: 5
seed: 7
temperature_c: 75.0
earth:
  total_field_nT: 48500
  dip_deg: 65
  declination_deg: 3.5
errors:
  inclinometer:
    quantize: true
    lsb_deg: 0.025
    noise_deg: 0.01
  magnetometer:
    gain: 1
    quantize: true
    noise_nT: 30
tools:
  - id: tool-1
    at_end: loop
    program:
      - {inclination_deg: 0.8, azimuth_deg: 120, toolface_deg: 45, hold_s: 20}
      - {inclination_deg: 12, azimuth_deg: 130, toolface_deg: 10, ramp_s: 20, hold_s: 30}
  - id: tool-2
    at_end: loop
    program:
      # A turntable at 5 deg inclination: toolface spins continuously.
      - spin: {inclination_deg: 5, azimuth_deg: 270, toolface_from_deg: 0,
               toolface_to_deg: 360, rate_deg_s: 12}
  - id: tool-3
    at_end: stop
    program:
      # A horizontal section drilled east, then the tool stops reporting.
      - {inclination_deg: 88, azimuth_deg: 90, toolface_deg: 0, hold_s: 30}
      - {inclination_deg: 92, azimuth_deg: 92, toolface_deg: 350, ramp_s: 30, hold_s: 30}
