# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Self-touching walls: the wall is a figure eight (it touches itself at one corner)
# and the east room has a zero-width spike; make_valid repairs both.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)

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
walls.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
smoke, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Robot starts in west
If you are sensing smoke then visit east
Visit west
Infinitely often not smoke
