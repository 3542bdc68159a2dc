# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Non-convex regions: an L-shaped hall between two rooms, kept whole (convexify: False).

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
light, 1

CompileOptions:
convexify: False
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
nonconvex.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
dark, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts
hall = p3
a = p2
b = p1
others = p4, p5

Spec: # Specification in structured English
Robot starts in a with false
Do light if and only if you are sensing dark and you are in hall
Visit a
Visit b
