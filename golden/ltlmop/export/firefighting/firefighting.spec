# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Exported by hindsight export-ltlmop from firefighting.spec.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
pick_up, 1
drop, 1
radio, 1
extinguish, 1

CompileOptions:
convexify: False
decompose: False
fastslow: False
parser: structured
symbolic: False
synthesizer: jtlv
use_region_bit_encoding: True

Customs: # List of custom propositions
carrying_item
alarm

RegionFile: # Relative path of region description file
firefighting.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
person, 1
fire, 1
hazardous_item, 1


======== SPECIFICATION ========

Spec: # Specification in structured English
# Initial conditions
Environment starts with false
Robot starts in porch with false

# Environment assumptions
If you were in porch then do not person
Always not (fire and hazardous_item)
Infinitely often sense not fire
Infinitely often sense not person
If you are sensing fire then sense not hazardous_item

# Safety
Do not extinguish unless you are sensing fire
Do radio if and only if you are sensing person
If you are sensing fire then do not living
If start of fire then do extinguish
If end of fire then do not extinguish
If you were activating extinguish and you are not sensing fire then do not extinguish
If you are sensing hazardous_item and you are not activating carrying_item then do pick_up
If you did not activate pick_up then do not drop
carrying_item is set on pick_up and reset on drop
alarm is toggled on start of fire or end of fire
If you are sensing person and you are not sensing fire then stay there

# Goals
Visit deck
Go to kitchen
Infinitely often do not radio
If you are not activating carrying_item then visit bedroom
If you are activating carrying_item then go to porch and stay there
If you sensed person then go to hallway
Infinitely often (living or kitchen)
