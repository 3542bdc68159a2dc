# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Topology-only: the regions have no polygons; Transitions alone say which connect.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
pick, 1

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
topology.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Robot starts in storage with false
Visit lab
Visit office
If you are in kitchen then do pick
Always not (office and pick)
