# A run of the LTLMoP firefighting project as it is (hindsight run names the LTLMoP .spec directly).
# The name does not end in .scenario.yaml, so the mission goldens' harness leaves it to
# tests/test_ltlmop_golden.py. A person is met in the kitchen, a hazardous item on the deck.
spec: firefighting.spec
start: porch
duration: 60
dt: 0.1
seed: 1
speed: 1.0
noise: 0.05
sample: 0.5
sensors: {person: false, hazardous_item: false}
events:
  - {sensor: person, value: true, on_entering: kitchen, for: 3}
  - {sensor: hazardous_item, value: true, on_entering: deck, for: 2}
