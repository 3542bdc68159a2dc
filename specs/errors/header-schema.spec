# The sensors must be a list of names, not a mapping.
map: ../maps/firefighting.map.yaml
sensors: {person: true}
actions: [radio]
---
Robot starts in porch
Visit kitchen
