# Table 5.1, Type 3: the requirement has happened while the condition held.
map: ../maps/restaurant.map.yaml
sensors: [customer]
---
Robot starts in entrance
Environment starts with false
While you are sensing customer then visit room2 at least once
