# Demo scenario for mwd-acquisition's simulator (compiled into the binary as its default).
# One tool: the paper's figure-7 attitude held still for a static survey, a turntable spin, a
# second survey station, then near vertical below the 2 deg toolface switch; then it loops.
# Format: services/acquisition/README.md.
rate_hz: 10
seed: 2010
temperature_c: 60.0
earth:
  total_field_nT: 50000
  dip_deg: 60
  declination_deg: 0
errors:
  inclinometer:          # ADIS16209: 0.025 deg/LSB
    quantize: true
    lsb_deg: 0.025
    noise_deg: 0.01
    bias_deg: [0.02, -0.015]
  magnetometer:          # HMC5843 at gain 1: 1300 counts/gauss, +-1.0 Ga
    gain: 1
    quantize: true
    noise_nT: 30
    hard_iron_nT: [60, -40, 25]
    soft_iron:
      - [1.004, 0.002, 0.000]
      - [0.002, 0.997, 0.001]
      - [0.000, 0.001, 1.002]
    misalignment_deg: [0.05, -0.03, 0.1]
tools:
  - id: tool-1
    at_end: loop
    program:
      # The paper's figure-7 attitude, held still long enough for a survey station.
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: 15}
      # Turntable: one full turn of toolface at 30 deg/s.
      - spin: {inclination_deg: 30, azimuth_deg: 89.4, toolface_from_deg: 132.1,
               toolface_to_deg: 492.1, rate_deg_s: 30}
      # Second survey station.
      - {inclination_deg: 45, azimuth_deg: 95, toolface_deg: 200, ramp_s: 10, hold_s: 20}
      # Back to near vertical: gravity toolface is ill-conditioned, the solver reports magnetic
      # toolface, and the azimuth shows how poorly it is defined there.
      - {inclination_deg: 0.5, azimuth_deg: 40, toolface_deg: 0, ramp_s: 15, hold_s: 10}
      - {inclination_deg: 1.5, azimuth_deg: 42, toolface_deg: 90, ramp_s: 10, hold_s: 5}
