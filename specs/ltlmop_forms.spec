# LTLMoP's forms in our grammar (docs/language.md "LTLMoP's other forms"): locatives,
# singular and plural group names, Add to / remove from, 'Always do X and do not Y', kinds: lenient.
map: maps/example1.map.yaml
sensors: [alarm, new_room]
actions: [guide, beep]
dialect: classic
kinds: lenient
---
Group Rooms is r0, r1, near r3
Robot starts in r2 with false
Environment starts with false
Visit each Room
If you are in near r0 and you are not in within 1 of r1 then do beep
Add to Rooms if and only if you are sensing new_room
If you are sensing alarm then remove from Rooms
If you are activating alarm then always do guide and do not beep
Infinitely often not alarm
