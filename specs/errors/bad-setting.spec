# A misspelt choice for the dialect.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
dialect: clasic
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
