<!-- The paper's Figure 6: the speech channel's lip funneler (higher priority)
     inhibits the smile of the emotion channel. The smile starts releasing
     Dmin- (0.3 s) before the funneler activates at 3 s and returns over
     Dmin+ after it ends. -->
<CONFIG tick_hz="100" resolution="paper" random_blinks="off" idle_motion="off" auto_signals="off"/>
<MOVEMENT channel="emotion" time="0" duration="12" onset="1" offset="1" zygomatic_major="0.8"/>
<MOVEMENT channel="speech" time="3" duration="3" onset="1" offset="1" orbicularis_oris_funneler="1"/>
