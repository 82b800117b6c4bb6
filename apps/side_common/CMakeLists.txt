# LCM glue shared by tandem-side and tandem-gains: channel names, gains
# request/ack codecs. The gains rules themselves live in apps/common.
tandem_library(side_common
  SOURCES channels.cpp gains_codec.cpp
  DEPS tandem::apps_common tandem::msgs)
