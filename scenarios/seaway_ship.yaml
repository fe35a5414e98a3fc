# A ship tows the towfish (PD) at 2 m/s in a moderate JONSWAP sea for 600 s, steered by LOS through a gentle 22 degree course change.
# The towing ship is the thesis's LNG carrier: its centre of gravity follows a prescribed
# track (turning at most 0.004 rad/s, a turning circle of 500 m radius at 2 m/s) and it
# heaves, rolls and pitches under the Froude-Krylov loads of the sea at zero speed; the
# tow point is at the stern, 3 m below the waterline, on its lever arm. The waves travel
# at 135 degrees from the bow toward starboard (bow-quartering from port, fixed to the
# hull), Hs 2.5 m (the top of sea state 4, "moderate"), Tp 10 s. The towfish holds its
# steady-tow depth on 200 m of the thesis cable, 20 elements.
# wave_response: identified runs the ship's identified LTI wave response instead.
# SI units; angles in rad.
duration: 600.0
tow_speed: 2.0
towing_end: ship
track: {heading_time_constant: 30.0, max_turn_rate: 0.004}
ship_lever_arm: [-138.0, 0.0, 6.0]
sea:
  spectrum: {significant_height: 2.5, peak_period: 10.0, peak_enhancement: 3.3}
  direction: 2.356194490192345
  seed: 0
wave_response: "true"
guidance:
  # 500 m north, then 22 degrees to starboard
  waypoints: [[0.0, 0.0], [500.0, 0.0], [1500.0, 400.0]]
  lookahead: 150.0
  acceptance_radius: 50.0
  switching: along_track
heading: {times: [0.0], values: [0.0]}
towfish_depth_change: {times: [0.0], values: [0.0]}
towfish_controller: pd
num_elements: 20
cable_time_step: 0.05
log_period: 0.5
