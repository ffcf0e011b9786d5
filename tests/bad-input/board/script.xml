<!-- A good script: the board cases stream it through a bad board file. -->
<MOVEMENT channel="emotion" time="0" duration="1" zygomatic_major="0.5"/>
