# A quantifier over a group with no members.
map: ../maps/example1.map.yaml
actions: [guide]
---
Group Safe is empty
If you are activating guide then visit any Safe
