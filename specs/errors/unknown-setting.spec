# A misspelt header key.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
dialekt: classic
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
