# "add to" without a sensor in the condition: which sensor finds the region?
map: ../maps/example1.map.yaml
actions: [guide]
---
Group Safe is r0, r1
If you are activating guide then do re-synthesize and add it to Safe
Visit r2
