# memnav without the people preview: the nominal law alone chooses where to go (docs/people.md).
preview:
  enabled: false
