# Thesis Example 1 (Sections 3.1 and 4.1): search and rescue with region groups.
map: ../maps/example1.map.yaml
sensors: [safe_new_region, dangerous_new_region]
actions: [guide]
dialect: classic
---
Group Safe is r0, r1
Group Dangerous is r2, r3
If you are not activating guide then visit all Dangerous
If you are activating guide then visit any Safe
If you are sensing safe_new_region then do re-synthesize and add it into Safe
If you are sensing dangerous_new_region then do re-synthesize and add it into Dangerous
