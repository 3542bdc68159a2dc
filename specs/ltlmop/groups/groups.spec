# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Plural and singular group names, Add to / remove from, 'Always do X and do Y',
# and an action phrase on a sensor (LTLMoP never checked kinds).

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
beep, 1
flash, 1

CompileOptions:
convexify: False
parser: structured
symbolic: False
use_region_bit_encoding: True
synthesizer: jtlv
fastslow: False
decompose: False

CurrentConfigName:
basicsim

Customs: # List of custom propositions

RegionFile: # Relative path of region description file
groups.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
new_corner, 1
alarm, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Group Corners is c1, c2, c3
Robot starts in c1 with false
Environment starts with false
Visit all Corners
If you are in any Corner then do flash
Add to Corners if and only if you are sensing new_corner
If you are sensing alarm then remove from Corners
If you are activating alarm then always do flash and do not beep
Infinitely often not alarm
