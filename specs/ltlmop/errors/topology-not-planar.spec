# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# ltlmop-topology-not-planar: five regions that all touch each other cannot be drawn.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)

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
topology-not-planar.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Visit a
Visit e
