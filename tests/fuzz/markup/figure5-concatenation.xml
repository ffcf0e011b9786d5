<!-- The paper's Figure 5: two movements of the jaw (masseter) in one channel.
     The second starts at 3 s while the first is still at its apex (0.8) and
     asks for less (0.5): the curve releases along the first movement's offset
     curve to 0.5, then follows the second movement. -->
<CONFIG tick_hz="100" random_blinks="off" idle_motion="off" auto_signals="off"/>
<MOVEMENT channel="emotion" time="1" duration="5" onset="1" offset="2" masseter="0.8"/>
<MOVEMENT channel="emotion" time="3" duration="7" onset="1.5" offset="2" masseter="0.5"/>
