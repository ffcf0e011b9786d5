<CONFIG tick_hz="48000"/>
