# Imported from the LTLMoP project groups.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: groups.map.yaml
sensors: [new_corner, alarm]
actions: [beep, flash]
customs: [_add_to_Corners, _remove_from_Corners]
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Group Corners is c1, c2, c3
Robot starts in c1 with false
Environment starts with false
Visit all Corners
If you are in any Corners then do flash
Do _add_to_Corners if and only if you are sensing new_corner
If you are sensing alarm then do _remove_from_Corners
If you are sensing alarm then do flash and do not beep
Infinitely often not alarm
