<PHONEME time="0" phones="h:0.08 @:0.06 l:0.07 oU:0.25"/>
