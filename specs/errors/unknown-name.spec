# A misspelt region.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchn
