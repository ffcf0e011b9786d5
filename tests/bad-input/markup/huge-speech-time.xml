<PHONEME time="1e9" phones="a:100"/>
