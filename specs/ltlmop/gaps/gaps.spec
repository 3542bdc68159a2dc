# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Pixel gaps: the rooms are drawn 4 pixels apart, so no two share an edge;
# LTLMoP's free space 'others' (boundary minus rooms minus the pillar) lets the robot cross.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
beep, 1

CompileOptions:
convexify: True
parser: structured
symbolic: False
use_region_bit_encoding: True
synthesizer: jtlv
fastslow: False
decompose: True

CurrentConfigName:
basicsim

Customs: # List of custom propositions

RegionFile: # Relative path of region description file
gaps.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
alarm, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Robot starts in office with false
Environment starts with false
Visit office
Visit store
Visit lab
Do beep if and only if you are sensing alarm
Always not pillar
