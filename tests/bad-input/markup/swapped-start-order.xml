<MOVEMENT channel="emotion" time="0" duration="2" zygomatic_major="0.5"/>
<MOVEMENT channel="emotion" time="0.5" duration="1" zygomatic_major="0.2"/>
