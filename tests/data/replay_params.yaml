# Parameters of the golden replay (tests/interop/test_bag_replay.py):
# formation-drag replay tests/data/formation3_2s --out OUT --params tests/data/replay_params.yaml
/**:
  ros__parameters:
    rate_hz: 20.0
    aircraft_ids: [lead, left1, right1]
    leader: lead
    model:
      panels: 12
    optimizer:
      iterations_per_cycle: 40   # each cycle converges, as before the per-cycle budget
