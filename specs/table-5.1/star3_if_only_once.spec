# Table 5.1, *3: requirement under a condition + 'only once'.
map: ../maps/restaurant.map.yaml
sensors: [customer, order]
actions: [greet]
---
Robot starts in entrance with false
Environment starts with false
If you are sensing customer then eventually visit room1 only once
If you are sensing order then do greet only once
