<!-- An expression sheet: the rest face, the six emotion displays at full
     intensity, a brow raise, a blink, a bilabial closure and a rounded
     vowel, one after another with a gap between them, so each has a clear
     apex (the time in brackets) for a still:
       rest 0 s · happiness 2.0 s · sadness 4.5 s · surprise 7.0 s
       fear 9.5 s · anger 12.0 s · disgust 14.5 s · brow raise 16.5 s
       blink 17.6 s (closed) · bilabial "m" 18.8 s · rounded "U" 19.75 s
     No random blinks, idle motion or automatic signals: what shows is what
     is written. -->
<CONFIG tick_hz="100" random_blinks="off" idle_motion="off" auto_signals="off"/>
<EMOTIONDISPLAY time="1" duration="2" Happiness="1.0"/>
<EMOTIONDISPLAY time="3.5" duration="2" Sadness="1.0"/>
<EMOTIONDISPLAY time="6" duration="2" Surprise="1.0"/>
<EMOTIONDISPLAY time="8.5" duration="2" Fear="1.0"/>
<EMOTIONDISPLAY time="11" duration="2" Anger="1.0"/>
<EMOTIONDISPLAY time="13.5" duration="2" Disgust="1.0"/>
<CONVSIGNAL time="16" duration="1" type="brow_raise" intensity="1"/>
<BLINK time="17.5" duration="0.3"/>
<PHONEME time="18.5" phones="@:150 m:300 @:150"/>
<PHONEME time="19.5" phones="U:500 _:100"/>
