# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# ltlmop-unknown-region: Transitions names a region the file does not have.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)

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
unknown-region.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Robot starts in dock
Visit shelf
