<CONFIG tick_hz="100"/>
<MOVMENT channel="emotion" time="0" duration="1" zygomatic_major="0.5"/>
