# 'between' two rooms that share a wall: no region lies between them
map: ../maps/example1.map.yaml
actions: [guide]
dialect: classic
---
Visit r0
Always not between r2 and r3 or guide
