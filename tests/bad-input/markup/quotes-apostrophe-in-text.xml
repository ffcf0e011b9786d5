<PHONEME time=‘0’ text=‘I’m fine’/>
