# Search and rescue in a partly known building (thesis Example 1, Sections 3.1 and 4.2), made a mission
# a simulation can show. "If the robot finds people, it will guide them back to one of the safe
# places": guiding starts when it senses a person and lasts until it is in a safe room (the thesis leaves
# `guide` free, so a lazy robot may guide forever in a safe room, or never). No assumption that the
# person goes away: with one, the strategy may stand and wait for it instead of guiding. Otherwise the
# robot patrols every dangerous room, and it re-synthesizes when it discovers a room
# (specs/search_and_rescue.scenario.yaml).
map: maps/example1.map.yaml
sensors: [person, safe_new_region, dangerous_new_region]
actions: [guide]
dialect: classic
exploration: depth-first
---
Group Safe is r0, r1
Group Dangerous is r2, r3
Environment starts with false
Robot starts in r0 with false
Do guide if and only if you are sensing person or (you were activating guide and you are not in any Safe)
If you are not activating guide then visit all Dangerous
If you are activating guide then visit any Safe
If you are sensing safe_new_region then do re-synthesize and add it into Safe
If you are sensing dangerous_new_region then do re-synthesize and add it into Dangerous
