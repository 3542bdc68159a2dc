# Table 5.1, *2: requirement + 'only once': visit once, never again.
map: ../maps/restaurant.map.yaml
---
Robot starts in entrance
Eventually visit check_in_desk only once
Repeatedly visit kitchen
