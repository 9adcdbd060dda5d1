# CLRVis on swimmer: the paper's settings. Every field and its default is documented in
# core/config.h; later components add their sections here.
env:
  name: swimmer
  seed: 0
render:
  width: 100
  height: 100
dds:
  domain_id: 0
  profile: clrvis_participant
