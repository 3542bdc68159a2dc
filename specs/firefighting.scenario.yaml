# A run of LTLMoP's firefighting mission (firefighting.spec) in the simulated house.
# A person is in the kitchen whenever the robot comes in (it radios and stays until they leave),
# a fire breaks out twice (it extinguishes), and a hazardous item turns up on the deck (it picks it
# up and carries it to the porch). Around 74 s the item turns up while the second fire burns, which
# breaks the assumption "Always not (fire and hazardous_item)": the trace shows one violation, and
# the robot waits until the fire is out, as LTLMoP's executor does.
spec: firefighting.spec
start: porch
duration: 120        # simulated seconds
dt: 0.1              # the fixed timestep, seconds
seed: 1
speed: 1.0           # metres per second
noise: 0.05          # velocity noise (standard deviation, m/s), drawn from the seed
sample: 0.25         # seconds between recorded poses
sensors: {person: false, fire: false, hazardous_item: false}
events:
  - {sensor: person, value: true, on_entering: kitchen, for: 3}
  - {sensor: fire, value: true, at: 20, for: 6}
  - {sensor: hazardous_item, value: true, on_entering: deck, for: 2}
  - {sensor: fire, value: true, at: 70, for: 5}
