# Thesis Listing 2 (Example 2, Section 4.3): the classroom assistant on a partially known map.
map: ../maps/classroom.map.yaml
sensors: [newClassroom, newOffice, hazardous, assignment]
actions: [flag]
dialect: classic
exploration: depth-first
---
Environment starts with false
Robot starts with false
Always not (newClassroom and newOffice)
Always not ((newClassroom or newOffice) and hazardous)
Group Classrooms is classroom1
Group Offices is office1
Do flag if and only if you are sensing hazardous
If you are sensing newClassroom then do re-synthesize and add to Classrooms
If you are sensing newOffice then do re-synthesize and add to Offices
If you are sensing newClassroom or you are sensing newOffice then stay
If you are not sensing newClassroom and you are not sensing newOffice then do not
    re-synthesize
If you are not sensing assignment and you are not activating re-synthesize then
    visit all Classrooms
If you are sensing assignment and you are not activating re-synthesize then visit
    all Offices
If you are not sensing hazardous and you are not sensing assignment and you are not
    activating re-synthesize then visit classroom2
If you are sensing hazardous then always not classroom2
