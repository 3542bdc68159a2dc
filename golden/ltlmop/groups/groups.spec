# Imported from the LTLMoP project groups.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: groups.map.yaml
sensors: [new_corner, alarm]
actions: [beep, flash]
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Group Corners is c1, c2, c3
Robot starts in c1 with false
Environment starts with false
Visit all Corners
If you are in any Corner then do flash
Add to Corners if and only if you are sensing new_corner
If you are sensing alarm then remove from Corners
If you are activating alarm then always do flash and do not beep
Infinitely often not alarm
