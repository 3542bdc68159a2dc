# Perfect-tense clauses joined by "and": each its own memory, so both have happened, at any times
# (the truck at one step, the kitchen at another); the memory of the sentence is set on both.
map: ../maps/restaurant.map.yaml
sensors: [truck]
---
Robot starts in entrance
Environment starts with false
After you have sensed truck and you have visited kitchen then visit loading_dock repeatedly
Repeatedly visit check_in_desk
