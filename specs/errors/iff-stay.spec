# 'go to ... and stay there' is a goal; it cannot be equivalent to a condition.
map: ../maps/firefighting.map.yaml
sensors: [fire]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing fire
Go to kitchen and stay there if and only if you are sensing fire
